# Allocation-proof harness tests (tests/support): filled in by the harness work.
