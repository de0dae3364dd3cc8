# The Python module's pytest suite (python/tests/) and the lessons of tutorial/python/, when the module is built.
if(TARGET vispnmpc)
  # pytest: the bound classes against independent truth (the C++ runner's metrics.json, identities, finite
  # differences) and their bad input; the install check runs cmake --install into a temporary prefix.
  add_test(NAME python-pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python-pytest PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VISPNMPC_BUILD_DIR=${CMAKE_BINARY_DIR};VISPNMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # The lessons of tutorial/python/ (doc/python.md), their figures under <build>/tutorial/python/.
  foreach(_lesson gate apriltag)
    add_test(NAME python-lesson-${_lesson}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tutorial/python/lesson_${_lesson}.py
              --out ${CMAKE_BINARY_DIR}/tutorial/python/${_lesson})
    set_tests_properties(python-lesson-${_lesson} PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg")
  endforeach()
endif()
