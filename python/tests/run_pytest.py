"""Runs pytest on the files given (ctest's entry point); exit 77, which ctest counts as skipped,
where pytest is not installed."""
import sys

try:
    import pytest
except ImportError:
    print("skipped: pytest is not installed (apt-get install python3-pytest)")
    sys.exit(77)

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]]))
