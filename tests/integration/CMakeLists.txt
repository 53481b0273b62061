# Integration tests: real binaries, real inputs.

# The `parapath` CLI in embedded mode and, with --server, against a
# parapath_server subprocess.
parapath_test(cli_test.cc LIBS parapath_convert parapath_test_svg_dom)
target_compile_definitions(cli_test PRIVATE PARAPATH_CLI="$<TARGET_FILE:parapath>"
                           PARAPATH_SERVER="$<TARGET_FILE:parapath_server>"
                           PARAPATH_VERSION="${PROJECT_VERSION}"
                           PARAPATH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_dependencies(cli_test parapath parapath_server)

# PlannerClient against PlannerServers in-process on port 0.
parapath_test(client_test.cc LIBS parapath_client_lib parapath_server_lib)

# OMPL's planar worlds from ../shared/scenes/ompl (skipped when absent).
parapath_test(ompl_worlds_test.cc LIBS parapath_convert parapath_core)
# G1 chains of parabolas on the same worlds (skipped when absent).
parapath_test(chain_worlds_test.cc LIBS parapath_convert parapath_core)

# --- The gRPC server: in-process (service_test) and as a process --------------
# Client stubs of grpc.health.v1.Health and grpc.reflection.v1alpha from
# grpc-proto, outside the source tree, so protoc runs by hand (include root
# /usr/share/grpc-proto, as in server/).
find_package(gRPC CONFIG REQUIRED)
set(PARAPATH_GRPC_PROTO_ROOT /usr/share/grpc-proto)
set(PARAPATH_TEST_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)

# Health: only the service stubs; the messages are server/'s
# parapath_health_proto, linked whole everywhere as parapath_server_lib does
# (one library may not be linked with two different features).
add_custom_command(
  OUTPUT ${PARAPATH_TEST_GEN_DIR}/grpc/health/v1/health.grpc.pb.cc
         ${PARAPATH_TEST_GEN_DIR}/grpc/health/v1/health.grpc.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PARAPATH_TEST_GEN_DIR}
  COMMAND protobuf::protoc -I ${PARAPATH_GRPC_PROTO_ROOT} --grpc_out=${PARAPATH_TEST_GEN_DIR}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          ${PARAPATH_GRPC_PROTO_ROOT}/grpc/health/v1/health.proto
  DEPENDS ${PARAPATH_GRPC_PROTO_ROOT}/grpc/health/v1/health.proto gRPC::grpc_cpp_plugin
  COMMENT "protoc --grpc_out grpc/health/v1/health.proto"
  VERBATIM)
add_library(parapath_test_health_grpc ${PARAPATH_TEST_GEN_DIR}/grpc/health/v1/health.grpc.pb.cc)
target_include_directories(parapath_test_health_grpc SYSTEM PUBLIC ${PARAPATH_TEST_GEN_DIR})
target_link_libraries(parapath_test_health_grpc PUBLIC gRPC::grpc++
                      "$<LINK_LIBRARY:WHOLE_ARCHIVE,parapath_health_proto>")

# Reflection: messages and stubs. Only for a binary that does not link
# libgrpc++_reflection (it holds the same generated code: duplicate
# registration aborts at start-up), so not with parapath_server_lib.
set(PARAPATH_REFLECTION_GEN ${PARAPATH_TEST_GEN_DIR}/grpc/reflection/v1alpha/reflection)
add_custom_command(
  OUTPUT ${PARAPATH_REFLECTION_GEN}.pb.cc ${PARAPATH_REFLECTION_GEN}.pb.h
         ${PARAPATH_REFLECTION_GEN}.grpc.pb.cc ${PARAPATH_REFLECTION_GEN}.grpc.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PARAPATH_TEST_GEN_DIR}
  COMMAND protobuf::protoc -I ${PARAPATH_GRPC_PROTO_ROOT} --cpp_out=${PARAPATH_TEST_GEN_DIR}
          --grpc_out=${PARAPATH_TEST_GEN_DIR}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          ${PARAPATH_GRPC_PROTO_ROOT}/grpc/reflection/v1alpha/reflection.proto
  DEPENDS ${PARAPATH_GRPC_PROTO_ROOT}/grpc/reflection/v1alpha/reflection.proto
          gRPC::grpc_cpp_plugin
  COMMENT "protoc grpc/reflection/v1alpha/reflection.proto"
  VERBATIM)
add_library(parapath_test_reflection_grpc ${PARAPATH_REFLECTION_GEN}.pb.cc
            ${PARAPATH_REFLECTION_GEN}.grpc.pb.cc)
target_include_directories(parapath_test_reflection_grpc SYSTEM PUBLIC ${PARAPATH_TEST_GEN_DIR})
target_link_libraries(parapath_test_reflection_grpc PUBLIC gRPC::grpc++ protobuf::libprotobuf)

# PlannerServer in-process on 127.0.0.1:0 with the generated Planner stub.
parapath_test(service_test.cc
  LIBS parapath_server_lib parapath_grpc parapath_convert parapath_core
       parapath_test_health_grpc)

# The 3D calls on an in-process server.
parapath_test(service3_test.cc
  LIBS parapath_server_lib parapath_grpc parapath_convert parapath_core
       parapath_test_health_grpc)

# The parapath_server binary as a child process: reflection, signals, drain.
parapath_test(server_process_test.cc
  LIBS parapath_grpc parapath_convert parapath_core parapath_test_health_grpc
       parapath_test_reflection_grpc)
target_compile_definitions(server_process_test PRIVATE
  PARAPATH_SERVER="$<TARGET_FILE:parapath_server>"
  PARAPATH_HEALTH_PROBE="$<TARGET_FILE:parapath_health_probe>"
  PARAPATH_VERSION="${PROJECT_VERSION}" PARAPATH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_dependencies(server_process_test parapath_server parapath_health_probe)

# The sample clients (client/python, client/node, buf curl from tools/buf)
# against a parapath_server child on port 0: the same paths as the embedded
# CLI, and reflection. One CTest test per client; each skips (exit 77) with a
# message when its tool is missing (scripts/install-node-deps.sh installs the
# npm packages).
find_program(PARAPATH_NODE_EXECUTABLE NAMES node nodejs)
foreach(client python node buf)
  add_test(NAME polyglot_${client}_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/polyglot_test.py
            --client ${client} --cli $<TARGET_FILE:parapath>
            --server-bin $<TARGET_FILE:parapath_server>
            --stubs "${PARAPATH_PYTHON_STUBS_DIR}" --repo ${PROJECT_SOURCE_DIR}
            --node "${PARAPATH_NODE_EXECUTABLE}"
            --buf ${PROJECT_SOURCE_DIR}/tools/buf/node_modules/.bin/buf)
  set_tests_properties(polyglot_${client}_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
endforeach()

# PlannerClient's retry policy (kRetryServiceConfig) against a server whose
# Planner answers UNAVAILABLE to its first calls.
parapath_test(client_retry_test.cc LIBS parapath_client_lib)

# Scale-out: three parapath_server processes behind Debian's nginx (a child
# process with docker/nginx.conf), 2,000 PlanPath calls through PlannerClient
# with one replica SIGKILLed midway: no call may fail. Skips without nginx
# (scripts/install-test-deps.sh installs it). About 5-10 s.
parapath_test(scale_out_test.cc
  LIBS parapath_client_lib parapath_convert parapath_test_health_grpc)
target_compile_definitions(scale_out_test PRIVATE
  PARAPATH_SERVER="$<TARGET_FILE:parapath_server>")
add_dependencies(scale_out_test parapath_server)
set_tests_properties(scale_out_test PROPERTIES
  TIMEOUT 120 LABELS "scale_out" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# The `parapath` CLI on 3D files, and its three.js viewer in headless Chromium.
parapath_test(cli3_test.cc LIBS parapath_convert)
target_compile_definitions(cli3_test PRIVATE PARAPATH_CLI="$<TARGET_FILE:parapath>"
                           PARAPATH_SERVER="$<TARGET_FILE:parapath_server>")
add_dependencies(cli3_test parapath parapath_server)
# TLS, mutual TLS and bearer tokens (docs/security.md) on PlannerServers
# in-process, with certificates made by the openssl program at run time
# (tests/integration/test_certificates.h).
parapath_test(security_test.cc
  LIBS parapath_server_lib parapath_client_lib parapath_test_health_grpc)

# The bad-input matrix: a table of spoiled requests over gRPC against one
# in-process PlannerServer with the default limits; each gets its code and a
# message naming the field, and the server keeps serving.
parapath_test(bad_input_matrix_test.cc
  LIBS parapath_server_lib parapath_grpc parapath_convert parapath_test_health_grpc)

# Faults on an in-process PlannerServer: connections dropped mid-stream
# (through a TCP proxy in the test), calls cancelled while mapping or queued,
# and a storm of short-deadline calls; the server must stop the orphaned work
# and keep serving. About 15 s.
parapath_test(fault_test.cc
  LIBS parapath_server_lib parapath_grpc parapath_convert parapath_test_health_grpc)
set_tests_properties(fault_test PROPERTIES TIMEOUT 180)

# ImportMap on an in-process PlannerServer: plans by the imported scene's id,
# endpoint cells, every bad input with its message (the server keeps
# serving), and the limits --max-map-cells, --max-edges, --max-message-bytes.
parapath_test(map_service_test.cc
  LIBS parapath_server_lib parapath_grpc parapath_render parapath_reference_map
       parapath_test_health_grpc)

# `parapath import` (maps and meshes) and `plan --map` (embedded and --server
# against a parapath_server child), with the map SVG.
parapath_test(cli_map_test.cc LIBS parapath_convert parapath_reference_map
              parapath_test_svg_dom)
target_compile_definitions(cli_map_test PRIVATE PARAPATH_CLI="$<TARGET_FILE:parapath>"
                           PARAPATH_SERVER="$<TARGET_FILE:parapath_server>")
add_dependencies(cli_map_test parapath parapath_server)
