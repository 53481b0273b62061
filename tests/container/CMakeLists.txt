# The container image (docker/Dockerfile) built and run with podman, called
# from the host with the Python sample client and the parapath CLI
# (container_test.sh says what it checks). Slow the first time on a machine
# (debootstrap of the base image, then the builder stage: several minutes);
# podman's layer cache makes later runs take seconds. Runs alone (RUN_SERIAL),
# so that the image build does not compete with the other tests for the cores.
# Skips (77), saying why, without root or podman (scripts/install-test-deps.sh),
# or where a trivial podman run fails (inside a container: overlay over
# overlayfs is unsupported, mknod is not permitted).
add_test(NAME container_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/container_test.sh
          --repo ${PROJECT_SOURCE_DIR} --cli $<TARGET_FILE:parapath>
          --probe $<TARGET_FILE:parapath_health_probe>
          --stubs "${PARAPATH_PYTHON_STUBS_DIR}")
set_tests_properties(container_test PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 1800 LABELS "container" RUN_SERIAL TRUE)
