# One folder per topic; each folder's CMakeLists adds its programs (vispnmpc_add_program).
vispnmpc_add_subdirectories()
