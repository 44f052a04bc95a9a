# One folder per program under test (tests/apps/<program>/CMakeLists.txt).
adrc_add_subdirectories()
