"""Request and response bodies, one module per resource (XBase/XCreate/XPublic)."""
