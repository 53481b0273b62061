# buf configuration of the parapath.v1 protos. This folder is the module root,
# the same include root (-I) that protoc uses for C++ and the other languages,
# so files register as "parapath/v1/<name>.proto".
version: v1
lint:
  use:
    - DEFAULT
  except:
    # design.md section 3 fixes the enum value names (SHORTEST, SAFEST,
    # CPS_CENTER, WIDEST_RANGE; FOUND, NO_PARABOLIC_PATH) because shared JSON
    # files use them: they carry no type-name prefix, and Objective's zero
    # value is SHORTEST (the default objective), not OBJECTIVE_UNSPECIFIED.
    - ENUM_VALUE_PREFIX
    - ENUM_ZERO_VALUE_SUFFIX
    # The service is parapath.v1.Planner and its unary calls take the fixed
    # PlanRequest and PlanResponse messages (design.md section 3), shared by
    # PlanPath, ComputeCps, StreamCps and PlanBatch, so that one request file
    # serves every call.
    - SERVICE_SUFFIX
    - RPC_REQUEST_STANDARD_NAME
    - RPC_RESPONSE_STANDARD_NAME
    - RPC_REQUEST_RESPONSE_UNIQUE
breaking:
  use:
    - FILE
