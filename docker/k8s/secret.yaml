# The database URL and the API keys (SHA-256 hashes only). Replace both values before applying;
# these hashes are those of "change-me-planner" and "change-me-admin".
apiVersion: v1
kind: Secret
metadata:
  name: waypath
  labels:
    app.kubernetes.io/name: waypath
type: Opaque
stringData:
  WAYPATH_DATABASE_URL: postgresql+psycopg://waypath:change-me@postgres:5432/waypath
  WAYPATH_API_KEYS: >-
    [{"name": "planner", "sha256": "430fcde12c0767bd9176cb4bbee3e7b5fa5c68a7d86e03d4489a931d32f31184", "scopes": ["plan", "store"]},
     {"name": "admin", "sha256": "ba30f59c2ec033f40fcd0f8dc89c9765a4d4ed51ee5140e915a8b3ccd2b43986", "scopes": ["plan", "store", "admin"]}]
