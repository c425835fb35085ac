"""Adapters: wire models <-> plain numpy inputs and results. One per resource."""
