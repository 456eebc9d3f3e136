# cmake --install into a temporary prefix, then the installed tools run from another folder.
armap_tool_test(test_tools_install SOURCES install_test.cpp)
target_compile_definitions(test_tools_install PRIVATE ARMAP_CMAKE_COMMAND="${CMAKE_COMMAND}")
