# parapath_proto: the C++ messages generated from parapath/v1/*.proto.
# parapath_convert: the one place that converts and validates proto <-> core,
# plus the JSON helpers (used by the server and the CLI's embedded mode).
find_package(Protobuf REQUIRED)

# The include root of every .proto: files register as "parapath/v1/<name>.proto"
# (reflection names them so). The gRPC service and the Python/Node stubs use the
# same root.
set(PARAPATH_PROTO_ROOT "${PROJECT_SOURCE_DIR}/proto" CACHE INTERNAL "protoc -I root")
set(PARAPATH_PROTO_GEN_DIR "${CMAKE_CURRENT_BINARY_DIR}/gen" CACHE INTERNAL
    "Generated C++ from the protos")

# google/rpc/status.proto (PlanBatchResponse.error) comes from googleapis,
# which Debian ships in golang-github-gogo-googleapis-dev (grpc-proto and
# libgrpc-dev do not have it). Its folder is a second protoc include root for
# every language; its C++ is generated once, into parapath_proto.
find_path(PARAPATH_GOOGLEAPIS_ROOT google/rpc/status.proto
  PATHS /usr/share/gocode/src/github.com/gogo/googleapis
  DOC "Include root holding google/rpc/status.proto")
if(NOT PARAPATH_GOOGLEAPIS_ROOT)
  message(FATAL_ERROR "google/rpc/status.proto not found: install Debian's "
                      "golang-github-gogo-googleapis-dev (scripts/install-deps.sh)")
endif()

# parapath_generate_cpp(<srcs_var> <hdrs_var> PROTOS <files relative to the root>...
#                       [GRPC] [ROOT <include root of the files>])
# Runs protoc on each file: <name>.pb.{h,cc}, and with GRPC also
# <name>.grpc.pb.{h,cc} through gRPC::grpc_cpp_plugin (the caller must have run
# find_package(gRPC CONFIG REQUIRED)). Outputs go to PARAPATH_PROTO_GEN_DIR,
# mirroring the files' paths under the root.
function(parapath_generate_cpp srcs_var hdrs_var)
  cmake_parse_arguments(ARG "GRPC" "ROOT" "PROTOS" ${ARGN})
  set(root ${PARAPATH_PROTO_ROOT})
  if(ARG_ROOT)
    set(root ${ARG_ROOT})
  endif()
  set(srcs)
  set(hdrs)
  foreach(proto ${ARG_PROTOS})
    get_filename_component(dir ${proto} DIRECTORY)
    get_filename_component(stem ${proto} NAME_WE)
    set(base "${PARAPATH_PROTO_GEN_DIR}/${dir}/${stem}")
    set(outputs "${base}.pb.cc" "${base}.pb.h")
    set(args --cpp_out=${PARAPATH_PROTO_GEN_DIR})
    set(deps protobuf::protoc)
    if(ARG_GRPC)
      list(APPEND outputs "${base}.grpc.pb.cc" "${base}.grpc.pb.h")
      list(APPEND args --grpc_out=${PARAPATH_PROTO_GEN_DIR}
           --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>)
      list(APPEND deps gRPC::grpc_cpp_plugin)
    endif()
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PARAPATH_PROTO_GEN_DIR}
      COMMAND protobuf::protoc -I ${PARAPATH_PROTO_ROOT} -I ${PARAPATH_GOOGLEAPIS_ROOT}
              ${args} ${root}/${proto}
      DEPENDS ${root}/${proto} ${deps}
      COMMENT "protoc ${proto}"
      VERBATIM)
    foreach(out ${outputs})
      if(out MATCHES "\\.cc$")
        list(APPEND srcs ${out})
      else()
        list(APPEND hdrs ${out})
      endif()
    endforeach()
  endforeach()
  set(${srcs_var} ${srcs} PARENT_SCOPE)
  set(${hdrs_var} ${hdrs} PARENT_SCOPE)
endfunction()

# The message files. The service file (with GRPC) is generated separately.
set(PARAPATH_MESSAGE_PROTOS
  parapath/v1/geometry.proto
  parapath/v1/scene.proto
  parapath/v1/cps.proto
  parapath/v1/plan.proto
  parapath/v1/queries.proto
  parapath/v1/scene3.proto
  parapath/v1/plan3.proto
  parapath/v1/map.proto
)
parapath_generate_cpp(message_srcs message_hdrs PROTOS ${PARAPATH_MESSAGE_PROTOS})
parapath_generate_cpp(status_srcs status_hdrs PROTOS google/rpc/status.proto
                      ROOT ${PARAPATH_GOOGLEAPIS_ROOT})

add_library(parapath_proto ${message_srcs} ${message_hdrs} ${status_srcs} ${status_hdrs})
# SYSTEM: generated headers are not held to the project's warning flags.
target_include_directories(parapath_proto SYSTEM PUBLIC ${PARAPATH_PROTO_GEN_DIR})
target_link_libraries(parapath_proto PUBLIC protobuf::libprotobuf)

find_package(OpenSSL REQUIRED)  # SHA-256 for content ids (content_id.h).
add_library(parapath_convert content_id.cc convert.cc convert3.cc json.cc)
target_include_directories(parapath_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_convert
  PUBLIC parapath_proto parapath_core absl::status absl::statusor absl::strings
  PRIVATE OpenSSL::Crypto parapath_warnings)

# parapath_convert_map: the map messages (map.proto) <-> core's occupancy
# grids, polygons and mesh files (proto/convert_map.h), apart from
# parapath_convert so that only what imports maps links GraphicsMagick and
# assimp (through parapath_io).
add_library(parapath_convert_map convert_map.cc)
target_include_directories(parapath_convert_map PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_convert_map
  PUBLIC parapath_convert parapath_map parapath_io parapath_proto parapath_core
  PRIVATE parapath_warnings)

# The gRPC service: messages plus the generated stubs (parapath_grpc).
find_package(gRPC CONFIG REQUIRED)
parapath_generate_cpp(service_srcs service_hdrs PROTOS parapath/v1/planner.proto GRPC)
add_library(parapath_grpc ${service_srcs} ${service_hdrs})
target_include_directories(parapath_grpc SYSTEM PUBLIC ${PARAPATH_PROTO_GEN_DIR})
target_link_libraries(parapath_grpc PUBLIC parapath_proto gRPC::grpc++)
