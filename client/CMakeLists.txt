# parapath CLI: filled in by the CLI work
