"""artic-env."""
