"""Wire models (pydantic v2) of the waypath HTTP API. No numerics, no routes."""
