# cmake --install of this build into a temporary prefix, which is then moved: the installed gso must run
# without the source and build trees. Label `install`: it copies the binary and runs a short scene.
add_test(NAME install.MovedPrefixRunsWithoutTheSourceTree
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(install.MovedPrefixRunsWithoutTheSourceTree PROPERTIES LABELS install TIMEOUT 300)
