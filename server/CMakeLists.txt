# server/: the gRPC adapter and its metrics endpoint.

# --- civetweb ---------------------------------------------------------------
# Debian's libcivetweb-dev ships a CMake config whose export set also names the
# civetweb *program* (/usr/bin/civetweb, package `civetweb`), so
# find_package(civetweb CONFIG) stops with a FATAL_ERROR unless that program is
# installed too. Use the config when it loads; otherwise import the library
# under the same target name, civetweb::civetweb (the C API), by hand.
if(NOT TARGET civetweb::civetweb)
  find_path(CIVETWEB_INCLUDE_DIR civetweb.h)
  find_library(CIVETWEB_LIBRARY civetweb)
  if(EXISTS "/usr/bin/civetweb" OR NOT CIVETWEB_INCLUDE_DIR OR NOT CIVETWEB_LIBRARY)
    find_package(civetweb CONFIG REQUIRED)
  else()
    add_library(civetweb::civetweb UNKNOWN IMPORTED)
    set_target_properties(civetweb::civetweb PROPERTIES
      IMPORTED_LOCATION "${CIVETWEB_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${CIVETWEB_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS}")
    message(STATUS "civetweb: ${CIVETWEB_LIBRARY} (imported without its CMake config)")
  endif()
endif()

# --- parapath_metrics -------------------------------------------------------
# The metrics registry (Prometheus text format 0.0.4) and its GET /metrics
# endpoint on civetweb. No gRPC, protobuf or logging library.
add_library(parapath_metrics
  metrics.cc
  metrics_http.cc
)
target_include_directories(parapath_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_metrics
  PUBLIC absl::status absl::statusor absl::strings Threads::Threads
  PRIVATE civetweb::civetweb parapath_warnings)

# --- parapath_server_lib and parapath_server --------------------------------
#   parapath_server_lib: the PlannerService service, health, reflection, limits and
#     config (server.cc, ...) over parapath_core, parapath_convert, gRPC,
#     spdlog and parapath_metrics;
#   parapath_server: the executable (main.cc) linking parapath_server_lib.

find_package(gRPC CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# grpc.health.v1 messages compiled into the server, so that reflection can
# describe the health service (gRPC's own health service does not register
# its descriptors). Outside the source tree: protoc by hand.
set(HEALTH_PROTO_ROOT /usr/share/grpc-proto)
set(HEALTH_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(
  OUTPUT ${HEALTH_GEN_DIR}/grpc/health/v1/health.pb.cc ${HEALTH_GEN_DIR}/grpc/health/v1/health.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HEALTH_GEN_DIR}
  COMMAND protobuf::protoc -I ${HEALTH_PROTO_ROOT} --cpp_out=${HEALTH_GEN_DIR}
          ${HEALTH_PROTO_ROOT}/grpc/health/v1/health.proto
  DEPENDS ${HEALTH_PROTO_ROOT}/grpc/health/v1/health.proto
  COMMENT "protoc grpc/health/v1/health.proto"
  VERBATIM)
add_library(parapath_health_proto ${HEALTH_GEN_DIR}/grpc/health/v1/health.pb.cc)
target_include_directories(parapath_health_proto SYSTEM PUBLIC ${HEALTH_GEN_DIR})
target_link_libraries(parapath_health_proto PUBLIC protobuf::libprotobuf)

add_library(parapath_server_lib
  auth.cc
  planner_service.cc
  read_file.cc
  server.cc
  tls.cc
)
target_include_directories(parapath_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_server_lib
  PUBLIC parapath_core parapath_convert parapath_convert_map parapath_grpc parapath_metrics
         gRPC::grpc++ parapath_build_info
  PRIVATE gRPC::grpc++_reflection spdlog::spdlog OpenSSL::Crypto
          parapath_warnings)
# Linked whole: nothing references the health descriptors by symbol, and the
# linker would drop them.
target_link_libraries(parapath_server_lib PRIVATE
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,parapath_health_proto>")

add_executable(parapath_server main.cc)
target_link_libraries(parapath_server PRIVATE parapath_server_lib CLI11::CLI11 spdlog::spdlog
                      absl::synchronization
                      parapath_warnings)

# parapath_health_probe: one grpc.health.v1 Check, exit 0 when SERVING (the
# container image's HEALTHCHECK; server/health_probe.cc). The service stubs
# are generated here; the messages are parapath_health_proto's.
add_custom_command(
  OUTPUT ${HEALTH_GEN_DIR}/grpc/health/v1/health.grpc.pb.cc
         ${HEALTH_GEN_DIR}/grpc/health/v1/health.grpc.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HEALTH_GEN_DIR}
  COMMAND protobuf::protoc -I ${HEALTH_PROTO_ROOT} --grpc_out=${HEALTH_GEN_DIR}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          ${HEALTH_PROTO_ROOT}/grpc/health/v1/health.proto
  DEPENDS ${HEALTH_PROTO_ROOT}/grpc/health/v1/health.proto gRPC::grpc_cpp_plugin
  COMMENT "protoc --grpc_out grpc/health/v1/health.proto (server/)"
  VERBATIM)
add_executable(parapath_health_probe health_probe.cc
               ${HEALTH_GEN_DIR}/grpc/health/v1/health.grpc.pb.cc)
target_link_libraries(parapath_health_probe PRIVATE parapath_health_proto gRPC::grpc++
                      CLI11::CLI11 parapath_build_info parapath_warnings)
