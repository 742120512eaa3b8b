# The console's page (web/): npm installs three.js and esbuild into the build folder, esbuild
# bundles web/src into BUILD/web/dist, which `itmnav view` serves. Skipped, with a message,
# when node or npm is missing (`itmnav view` then says the page is not built).
option(ITMNAV_BUILD_WEB "Bundle the console's page with npm and esbuild" ON)
set(ITMNAV_WEB_DIST "")
find_program(ITMNAV_NPM npm)
find_program(ITMNAV_NODE node)
if(NOT ITMNAV_BUILD_WEB)
  message(STATUS "console page: not built (ITMNAV_BUILD_WEB=OFF)")
elseif(NOT ITMNAV_NPM OR NOT ITMNAV_NODE)
  message(STATUS "console page: not built (node or npm not found; scripts/install-deps.sh installs them)")
else()
  set(web_src ${CMAKE_SOURCE_DIR}/web)
  set(web_build ${CMAKE_BINARY_DIR}/web)
  set(ITMNAV_WEB_DIST ${web_build}/dist)
  file(MAKE_DIRECTORY ${web_build})
  file(GLOB web_sources CONFIGURE_DEPENDS ${web_src}/src/*)
  add_custom_command(
    OUTPUT ${web_build}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${web_build}
    COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/package.json ${web_src}/package-lock.json ${web_build}/
    COMMAND ${ITMNAV_NPM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${web_build}
    DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
    COMMENT "npm ci (three.js, esbuild, playwright-core) for the console page")
  add_custom_command(
    OUTPUT ${ITMNAV_WEB_DIST}/console.js ${ITMNAV_WEB_DIST}/index.html
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${web_src}/src ${web_build}/src
    COMMAND ${web_build}/node_modules/.bin/esbuild ${web_build}/src/main.js --bundle --minify --sourcemap
            --target=es2020 --log-level=warning --outfile=${ITMNAV_WEB_DIST}/console.js
    COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/src/index.html ${ITMNAV_WEB_DIST}/index.html
    WORKING_DIRECTORY ${web_build}
    DEPENDS ${web_build}/node_modules/.package-lock.json ${web_sources}
    COMMENT "esbuild: the console page")
  add_custom_target(itmnav_web ALL DEPENDS ${ITMNAV_WEB_DIST}/console.js ${ITMNAV_WEB_DIST}/index.html)
  message(STATUS "console page: bundled into ${ITMNAV_WEB_DIST}")
endif()
