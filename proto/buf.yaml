# buf configuration of the parapath.v1 protos. This folder is the module root,
# the same include root (-I) that protoc uses for C++ and the other languages,
# so files register as "parapath/v1/<name>.proto".
#
# The protos import google/rpc/status.proto, which buf cannot fetch here (no
# registry), so scripts/buf-check.sh builds an image with protoc (this folder
# plus the system's googleapis protos) and runs buf on that image, limited to
# parapath/v1 with --path.
version: v2
lint:
  use:
    - STANDARD
breaking:
  use:
    - FILE
