# What a new user meets (issue 22): every README command run against this build
# (readme_commands.py: the substitutions and skips it applies are listed in its output), progress
# on a terminal (progress_tty.py, a pseudo-terminal), and the installed man page and completion.
set(_py /usr/bin/python3)  # Debian's python (scripts target it, not a pyenv one first on PATH)
add_test(NAME readme.commands
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.py --source ${PROJECT_SOURCE_DIR}
                 --build ${PROJECT_BINARY_DIR} --readme README.md --readme problems/routing/README.md)
# About 2-3 minutes on 2 loaded cores (the smoke suite twice, a sweep, TL Jacobians in a fresh cache).
set_tests_properties(readme.commands PROPERTIES TIMEOUT 900)
add_test(NAME readme.progress_tty
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/progress_tty.py --exe $<TARGET_FILE:areabench>
                 --source ${PROJECT_SOURCE_DIR})
set_tests_properties(readme.progress_tty PROPERTIES TIMEOUT 180)
add_test(NAME readme.installed_docs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_docs.sh ${PROJECT_BINARY_DIR} $<TARGET_FILE:areabench>)
set_tests_properties(readme.installed_docs PROPERTIES TIMEOUT 120)
