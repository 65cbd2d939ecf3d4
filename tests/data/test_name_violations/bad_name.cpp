// Negative control for tests/test_names.cmake (never compiled).
TEST_CASE("a name; with a semicolon") {}
