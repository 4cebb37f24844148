# clearrig_web: the CivetWeb JSON API and the embedded dashboard (web/assets/ compiled in).
file(GLOB web_asset_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/assets CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/assets/*)
list(SORT web_asset_files)
set(web_asset_deps "")
foreach(f ${web_asset_files})
  list(APPEND web_asset_deps ${CMAKE_CURRENT_SOURCE_DIR}/assets/${f})
endforeach()
set(web_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)
string(REPLACE ";" "," web_asset_list "${web_asset_files}")
add_custom_command(
  OUTPUT ${web_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_assets_cc} -DASSET_DIR=${CMAKE_CURRENT_SOURCE_DIR}/assets
          "-DFILES=${web_asset_list}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${web_asset_deps} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding dashboard assets"
  VERBATIM)

add_library(clearrig_web api.cc query.cc server.cc json_reader.cc reader_pool.cc render.cc report.cc
            ${web_assets_cc})
clearrig_set_warnings(clearrig_web)
target_include_directories(clearrig_web PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(clearrig_web PRIVATE CLEARRIG_VERSION="${CLEARRIG_VERSION}")
target_link_libraries(clearrig_web PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE clearrig_compare clearrig_db clearance_geometry civetweb::civetweb Threads::Threads)

# TLS for `clearance serve` on Debian 12 (web/tls_shim/ssl_shim.c says why): a shared object with
# the soname libssl.so that server.cc loads before CivetWeb initialises TLS.
find_package(OpenSSL REQUIRED)
add_library(clearrig_ssl_shim SHARED tls_shim/ssl_shim.cc)
set_target_properties(clearrig_ssl_shim PROPERTIES NO_SONAME ON LINK_FLAGS "-Wl,-soname,libssl.so")
target_link_libraries(clearrig_ssl_shim PRIVATE OpenSSL::SSL)
add_dependencies(clearrig_web clearrig_ssl_shim)
target_compile_definitions(clearrig_web PRIVATE CLEARRIG_SSL_SHIM="$<TARGET_FILE:clearrig_ssl_shim>")
target_link_libraries(clearrig_web PRIVATE ${CMAKE_DL_LIBS})
