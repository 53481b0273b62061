# parapath_python_stubs: the Python modules of the sample client
# (client/python/parapath_client.py), generated at build time into
# build/python/ and never committed:
#   parapath/v1/<name>_pb2.py and planner_pb2_grpc.py   include root proto/, so
#       the files register as "parapath/v1/<name>.proto", as in C++ and Node;
#   google/rpc/status_pb2.py   from googleapis (PARAPATH_GOOGLEAPIS_ROOT, see
#       proto/CMakeLists.txt), imported by plan_pb2.py and plan3_pb2.py;
#   grpc_std/health/v1/health_pb2{,_grpc}.py and
#   grpc_std/reflection/v1alpha/reflection_pb2{,_grpc}.py   from grpc-proto,
#       mapped to the package grpc_std (protoc -I grpc_std=<grpc-proto>/grpc)
#       because a generated grpc/ folder would shadow the grpc package.
# Uses Debian's grpc_python_plugin (protobuf-compiler-grpc); python3-grpc-tools
# is too old for proto3 `optional`.
find_package(Protobuf REQUIRED)
find_program(PARAPATH_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(NOT PARAPATH_GRPC_PYTHON_PLUGIN)
  message(WARNING "grpc_python_plugin not found (Debian: protobuf-compiler-grpc): "
                  "no Python stubs; the Python client tests will skip")
  return()
endif()

set(PARAPATH_PYTHON_STUBS_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL
    "Generated Python stubs of the sample client")
set(grpc_proto_root /usr/share/grpc-proto)
set(out ${PARAPATH_PYTHON_STUBS_DIR})
set(plugin --plugin=protoc-gen-grpc_python=${PARAPATH_GRPC_PYTHON_PLUGIN})

# The parapath.v1 messages (no services: no _pb2_grpc.py) and the service.
file(GLOB parapath_protos CONFIGURE_DEPENDS RELATIVE ${PARAPATH_PROTO_ROOT}
     ${PARAPATH_PROTO_ROOT}/parapath/v1/*.proto)
list(REMOVE_ITEM parapath_protos parapath/v1/planner.proto)
set(message_sources)
set(message_outputs)
foreach(proto ${parapath_protos})
  string(REGEX REPLACE "\\.proto$" "_pb2.py" py ${proto})
  list(APPEND message_sources ${PARAPATH_PROTO_ROOT}/${proto})
  list(APPEND message_outputs ${out}/${py})
endforeach()
add_custom_command(
  OUTPUT ${message_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
  COMMAND protobuf::protoc -I ${PARAPATH_PROTO_ROOT} -I ${PARAPATH_GOOGLEAPIS_ROOT}
          --python_out=${out} ${message_sources}
  DEPENDS ${message_sources} protobuf::protoc
  COMMENT "protoc --python_out parapath/v1 messages"
  VERBATIM)
add_custom_command(
  OUTPUT ${out}/parapath/v1/planner_pb2.py ${out}/parapath/v1/planner_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
  COMMAND protobuf::protoc -I ${PARAPATH_PROTO_ROOT} -I ${PARAPATH_GOOGLEAPIS_ROOT}
          --python_out=${out} --grpc_python_out=${out} ${plugin}
          ${PARAPATH_PROTO_ROOT}/parapath/v1/planner.proto
  DEPENDS ${PARAPATH_PROTO_ROOT}/parapath/v1/planner.proto protobuf::protoc
          ${PARAPATH_GRPC_PYTHON_PLUGIN}
  COMMENT "protoc --python_out --grpc_python_out parapath/v1/planner.proto"
  VERBATIM)

# google.rpc.Status, from googleapis.
add_custom_command(
  OUTPUT ${out}/google/rpc/status_pb2.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
  COMMAND protobuf::protoc -I ${PARAPATH_GOOGLEAPIS_ROOT} --python_out=${out}
          ${PARAPATH_GOOGLEAPIS_ROOT}/google/rpc/status.proto
  DEPENDS ${PARAPATH_GOOGLEAPIS_ROOT}/google/rpc/status.proto protobuf::protoc
  COMMENT "protoc --python_out google/rpc/status.proto"
  VERBATIM)

# Health and reflection v1alpha from grpc-proto, as the package grpc_std.
set(std_protos health/v1/health.proto reflection/v1alpha/reflection.proto)
set(std_sources)
set(std_outputs)
foreach(proto ${std_protos})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  list(APPEND std_sources ${grpc_proto_root}/grpc/${proto})
  list(APPEND std_outputs ${out}/grpc_std/${stem}_pb2.py ${out}/grpc_std/${stem}_pb2_grpc.py)
endforeach()
add_custom_command(
  OUTPUT ${std_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
  COMMAND protobuf::protoc -I grpc_std=${grpc_proto_root}/grpc --python_out=${out}
          --grpc_python_out=${out} ${plugin} grpc_std/health/v1/health.proto
          grpc_std/reflection/v1alpha/reflection.proto
  DEPENDS ${std_sources} protobuf::protoc ${PARAPATH_GRPC_PYTHON_PLUGIN}
  COMMENT "protoc --python_out --grpc_python_out grpc health and reflection v1alpha"
  VERBATIM)

add_custom_target(parapath_python_stubs ALL
  DEPENDS ${message_outputs} ${out}/google/rpc/status_pb2.py ${out}/parapath/v1/planner_pb2.py
          ${out}/parapath/v1/planner_pb2_grpc.py ${std_outputs})
