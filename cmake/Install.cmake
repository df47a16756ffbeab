# Installation and the exported CMake package (find_package(areabench) in another project).
#
# Every library target named areabench_<x> defined anywhere in the tree is found here (directory
# walk), gets the export name areabench::<x> (and that alias in this build), has its public include
# folders installed to <prefix>/include and exported as such, and is installed with the export set
# areabenchTargets; the command goes to <bindir>. The libraries are static: their private links
# (nlohmann_json, fmt, SQLite, Boost) are found again by areabenchConfig.cmake
# (cmake/areabenchDependencies.cmake, installed beside it). The plugins (MODULE libraries, not
# linkable, so not exported) install themselves to lib/areabench/plugins (cmake/Plugins.cmake).
include(CMakePackageConfigHelpers)

function(_areabench_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    _areabench_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

_areabench_collect_targets(${PROJECT_SOURCE_DIR} _all_targets)
set(_libraries)
foreach(t ${_all_targets})
  if(NOT t MATCHES "^areabench_")
    continue()
  endif()
  get_target_property(type ${t} TYPE)
  if(NOT type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|INTERFACE_LIBRARY|OBJECT_LIBRARY)$")
    continue()
  endif()
  get_target_property(imported ${t} IMPORTED)
  get_target_property(src ${t} SOURCE_DIR)
  if(imported OR src MATCHES "^${PROJECT_SOURCE_DIR}/tests(/|$)")
    continue()  # imported, or a test helper library
  endif()
  list(APPEND _libraries ${t})
  string(REGEX REPLACE "^areabench_" "" short ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
  if(NOT TARGET areabench::${short})
    add_library(areabench::${short} ALIAS ${t})
  endif()
  # Public include folders: the build-tree path while building, <prefix>/include once installed.
  get_target_property(incs ${t} INTERFACE_INCLUDE_DIRECTORIES)
  if(incs)
    set(new_incs)
    set(has_install_include FALSE)
    foreach(inc ${incs})
      if(inc MATCHES "^\\$<" OR NOT IS_ABSOLUTE "${inc}")
        list(APPEND new_incs "${inc}")  # already a generator expression (or relative): as written
        continue()
      endif()
      cmake_path(IS_PREFIX PROJECT_SOURCE_DIR "${inc}" NORMALIZE in_src)
      cmake_path(IS_PREFIX PROJECT_BINARY_DIR "${inc}" NORMALIZE in_bin)
      if(in_src OR in_bin)
        list(APPEND new_incs "$<BUILD_INTERFACE:${inc}>")
        install(DIRECTORY "${inc}/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
                FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")
        set(has_install_include TRUE)
      else()
        list(APPEND new_incs "${inc}")
      endif()
    endforeach()
    if(has_install_include)
      list(APPEND new_incs "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    endif()
    set_target_properties(${t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${new_incs}")
  endif()
endforeach()
set(AREABENCH_LIBRARIES ${_libraries} CACHE INTERNAL "areabench libraries (installed and exported)")

install(TARGETS ${_libraries} EXPORT areabenchTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS areabench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff ${PROJECT_SOURCE_DIR}/CHANGELOG.md
              ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/instances/ DESTINATION ${CMAKE_INSTALL_DATADIR}/areabench/instances)
# The pipe example beside the instances (suites/byo-smoke.json runs ../../examples/pipe/...), and
# the protocol it speaks.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/pipe/ DESTINATION ${CMAKE_INSTALL_DATADIR}/areabench/examples/pipe)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/protocol/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/protocol)

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/areabench)
install(EXPORT areabenchTargets NAMESPACE areabench:: DESTINATION ${_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/areabenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/areabenchConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/areabenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
configure_file(${PROJECT_SOURCE_DIR}/cmake/areabenchDependencies.cmake.in ${PROJECT_BINARY_DIR}/areabenchDependencies.cmake @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/areabenchConfig.cmake ${PROJECT_BINARY_DIR}/areabenchConfigVersion.cmake
              ${PROJECT_BINARY_DIR}/areabenchDependencies.cmake ${PROJECT_SOURCE_DIR}/cmake/areabenchSolverPlugin.cmake
        DESTINATION ${_cmake_dir})


# The man page (help2man, from `areabench --help` and every subcommand's --help) and the bash
# completion (`areabench completion bash`), generated from the built command by cmake/Docs.cmake
# and installed with it: share/man/man1/areabench.1, share/bash-completion/completions/areabench.
find_program(AREABENCH_HELP2MAN help2man)
set(_docs_out ${PROJECT_BINARY_DIR}/share)
set(_completion ${_docs_out}/bash-completion/completions/areabench)
set(_man ${_docs_out}/man/man1/areabench.1)
set(_docs_outputs ${_completion})
if(AREABENCH_HELP2MAN)
  list(APPEND _docs_outputs ${_man})
else()
  message(WARNING "help2man not found (apt-get install help2man; scripts/setup.sh does): no man page is built or installed")
endif()
add_custom_command(OUTPUT ${_docs_outputs}
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:areabench> -DHELP2MAN=${AREABENCH_HELP2MAN} -DMAN=${_man}
          -DCOMPLETION=${_completion} -P ${PROJECT_SOURCE_DIR}/cmake/Docs.cmake
  DEPENDS areabench ${PROJECT_SOURCE_DIR}/cmake/Docs.cmake
  COMMENT "areabench: man page and bash completion from the command's help" VERBATIM)
add_custom_target(areabench_docs ALL DEPENDS ${_docs_outputs})
install(FILES ${_completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT docs)
if(AREABENCH_HELP2MAN)
  install(FILES ${_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT docs)
endif()
