# cmake --install: the libraries, public headers, GLSL sources, the ossa
# program and a CMake package: find_package(Ossa) gives Ossa::engine (every
# module), each module as Ossa::<module> (Ossa::core, Ossa::assets, ...) and Ossa::collada.
include(CMakePackageConfigHelpers)
set(ossa_module_targets)
foreach(m ${OSSA_ENGINE_MODULES})
  list(APPEND ossa_module_targets ossa_${m})
endforeach()
install(TARGETS ${ossa_module_targets} ossa_engine ossa_collada EXPORT OssaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET ossa_collada_plugin)
  install(TARGETS ossa_collada_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/ossa/plugins)
endif()
install(TARGETS ossa_image_oiio LIBRARY DESTINATION ${OSSA_IMAGE_MODULE_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/ossa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/importers/collada/include/ossa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ossa/shaders)
install(EXPORT OssaTargets NAMESPACE Ossa:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Ossa)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/OssaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/OssaConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Ossa)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/OssaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/OssaConfig.cmake ${PROJECT_BINARY_DIR}/OssaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Ossa)
