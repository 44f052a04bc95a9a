# One folder per program (apps/<program>/CMakeLists.txt); a main only wires libraries together.
adrc_add_subdirectories()
