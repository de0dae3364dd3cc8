# Programs that are tools rather than lessons: the scenario runner, the Monte-Carlo evaluation, the recorder of the
# sequences in data/, and the closed-loop development tool. One folder per program; each folder's CMakeLists adds it
# (vispnmpc_add_program) under its historical binary name in build/bin.
vispnmpc_add_subdirectories()
