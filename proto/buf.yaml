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
breaking:
  use:
    - FILE
