# SPDX-License-Identifier: MIT
# The Python module on meshes built in NumPy and on the built-in examples.
add_test(NAME python.module COMMAND ${Python_EXECUTABLE} -m unittest -v test_rmiq
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.module PROPERTIES ENVIRONMENT
                     "PYTHONPATH=$<TARGET_FILE_DIR:rmiq_python>;PYTHONDONTWRITEBYTECODE=1")
