"""Alembic migrations of waypath's database (applied by :func:`service.db.upgrade`)."""
