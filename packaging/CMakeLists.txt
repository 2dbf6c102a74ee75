# Desktop integration and the Debian package (cpack -G DEB in a build folder).
install(FILES penumbra.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PENUMBRA_ICON_SVG} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES penumbra-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME penumbra.xml)
install(FILES org.penumbra.Penumbra.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)

# The SDK's CMake package: find_package(Penumbra 0.2 REQUIRED COMPONENTS Widgets) (docs/sdk.md).
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/scripts/cmake/PenumbraConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/PenumbraConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra)
# Before 1.0 a minor version may break the API (docs/sdk.md): 0.2 is compatible with 0.2.x only.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/PenumbraConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/PenumbraConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/PenumbraConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Penumbra COMPONENT development)

set(CPACK_PACKAGE_NAME penumbra)
set(CPACK_PACKAGE_VENDOR "The Penumbra developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Seismic interpretation with directional-occlusion volume rendering")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "penumbra@example.org")
set(CPACK_PACKAGE_INSTALL_DIRECTORY penumbra)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE ${PROJECT_HOMEPAGE_URL})
# Refresh the MIME and desktop databases so that double-clicking a .penumbra file opens Penumbra.
configure_file(postinst.in ${CMAKE_CURRENT_BINARY_DIR}/postinst @ONLY)
configure_file(postinst.in ${CMAKE_CURRENT_BINARY_DIR}/postrm @ONLY)
# Two packages: penumbra (component runtime: the app, the shared libraries, the desktop files)
# and penumbra-dev (component development: headers and the CMake package).
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME penumbra)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME penumbra-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "penumbra (= ${PROJECT_VERSION}), libglm-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION "Penumbra SDK: headers and CMake package for hosts that embed Penumbra")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA "${CMAKE_CURRENT_BINARY_DIR}/postinst;${CMAKE_CURRENT_BINARY_DIR}/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
