# Docs that cannot drift (issue 18): tests/docs/architecture.py checks the one-way module rule
# on the CMake links and the #include graph of lib/, that docs/architecture.md's dependency
# picture is the one generated from them, and that nothing cites notes outside the
# repository.  Label `docs`; host builds only (the check reads the source tree, the same on
# every target).  Included from tests/CMakeLists.txt.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    set(_otl_arch_cmd ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/architecture.py)
  else()
    # No python3: the checks must not vanish silently.
    set(_otl_arch_cmd ${CMAKE_COMMAND} -E echo "python3 not found: apt-get install python3, then re-run cmake")
  endif()
  add_test(NAME otl_architecture COMMAND ${_otl_arch_cmd} --check --root ${PROJECT_SOURCE_DIR})
  # Negative control: every check fires on a small tree made to break it.
  add_test(NAME otl_architecture_detects_violations COMMAND ${_otl_arch_cmd} --self-test)
  set_tests_properties(otl_architecture otl_architecture_detects_violations PROPERTIES
    LABELS docs PASS_REGULAR_EXPRESSION "architecture check: one-way rule kept|self-test: every check fires")
endif()
