# parapath_proto: filled in by the proto work
