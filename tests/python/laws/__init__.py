"""Python laws the tests run through vsrun (tests/python/test_python_laws.py)."""
