# style.clang_format: the formatted folders (scripts/check_format.sh) follow .clang-format; fails
# listing the files that do not. Needs clang-format-14 (scripts/setup.sh installs it).
add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
# style.clang_tidy: the agreed clang-tidy checks (.clang-tidy) on the folders of
# scripts/check_tidy.sh, every warning an error. Needs clang-tidy-14 and this build's
# compile_commands.json.
add_test(NAME style.clang_tidy COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_tidy.sh ${PROJECT_BINARY_DIR})
set_tests_properties(style.clang_tidy PROPERTIES TIMEOUT 900)
