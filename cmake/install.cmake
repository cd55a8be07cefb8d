# cmake --install: headers, libshs.so and libshs.a, libshs_tools.a, the shs command, its
# profiles, a CMake package and a pkg-config file. find_package(shs 2 CONFIG) gives shs::engine
# and shs::engine_static; COMPONENTS tools adds shs::tools (and needs OpenEXR), in its own
# export set so that a renderer that only samples needs no OpenEXR. add_subdirectory gives the
# same names. pkg-config describes the engine alone: shs::tools links the static engine's
# internals, which libshs.so hides.
include(CMakePackageConfigHelpers)
set(SHS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/shs)

install(TARGETS shs_engine_shared shs_engine EXPORT shsTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS shs_tools EXPORT shsToolsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS shs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine/include/shs engine/tools/include/shs
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shs/profiles
        FILES_MATCHING PATTERN "*.json")
install(EXPORT shsTargets NAMESPACE shs:: DESTINATION ${SHS_CMAKE_DIR})
install(EXPORT shsToolsTargets NAMESPACE shs:: DESTINATION ${SHS_CMAKE_DIR})

configure_package_config_file(cmake/shsConfig.cmake.in ${PROJECT_BINARY_DIR}/shsConfig.cmake
                              INSTALL_DESTINATION ${SHS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shsConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shsConfig.cmake ${PROJECT_BINARY_DIR}/shsConfigVersion.cmake
        DESTINATION ${SHS_CMAKE_DIR})

# Libs.private and Requires.private: what linking libshs.a (pkg-config --static) needs besides.
# The prefix is found from the file's own place, so that the package can be moved.
file(RELATIVE_PATH SHS_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" SHS_PC_TO_PREFIX "${SHS_PC_TO_PREFIX}")
configure_file(cmake/shs.pc.in ${PROJECT_BINARY_DIR}/shs.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/shs.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
