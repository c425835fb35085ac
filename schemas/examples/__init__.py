"""Named OpenAPI examples, one module per endpoint; each must work when tried from /docs."""
