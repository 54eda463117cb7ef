# `monosl serve`: the measurement station — modules, triggers, the results
# store (SQLite, PostgreSQL), the HTTP API with its event stream and
# metrics, MQTT, and the web page built into the program. Its
# dependencies are found in cmake/monosl_parts.cmake (MONOSL_WITH_STATION;
# the PostgreSQL store: MONOSL_WITH_POSTGRES).

set(web_folder ${PROJECT_SOURCE_DIR}/web)
set(web_assets index.html app.js charts.js inspect.js style.css door.svg)
set(web_sources ${web_assets})
list(TRANSFORM web_sources PREPEND ${web_folder}/)
set(web_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)
string(REPLACE ";" "," web_asset_names "${web_assets}")
add_custom_command(
  OUTPUT ${web_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${web_assets_cc} -DASSETS=${web_asset_names} -DFOLDER=${web_folder}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  DEPENDS ${web_sources} ${PROJECT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  COMMENT "Building the station page into the program")

# What the station reads from outside before anything else sees it (its
# configuration, request bodies' tolerances, upload headers): on core and the
# gap & flush options it names (the reference side), so that fuzz/fuzz_station
# builds without the rest.
add_library(monosl_station_input STATIC station_config.cc config_section.cc inspection_plan.cc base64.cc access.cc iso_time.cc)
target_include_directories(monosl_station_input PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(monosl_station_input PUBLIC monosl_core monosl_gapflush PkgConfig::OPENSSL)

if(MONOSL_HAS_POSTGRES)
  set(postgres_source postgres_store.cc)
else()
  set(postgres_source postgres_not_built.cc)
endif()
monosl_module(station
  SOURCES measurer.cc gapflush_measurer.cc surface_measurer.cc slip_measurer.cc station_module.cc
          results_store.cc sqlite_store.cc ${postgres_source} frame_keeper.cc event_hub.cc metrics.cc capability.cc
          results_csv.cc control_chart.cc qdas_export.cc inspection_report.cc inspections.cc station.cc connection_threads.cc http_server.cc ${web_assets_cc}
  DEPS monosl_station_input monosl_core monosl_acquire monosl_gapflush monosl_surface monosl_slip monosl_io monosl_sinks
       PkgConfig::HTTPLIB PkgConfig::SQLITE PkgConfig::OPENSSL
  TEST_DEPS monosl_testing)
if(MONOSL_HAS_POSTGRES)
  target_link_libraries(monosl_station PUBLIC PkgConfig::PQXX)
endif()
