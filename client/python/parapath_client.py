#!/usr/bin/python3
"""A sample Python client of the parapath.v1.Planner gRPC service.

    parapath_client.py --server HOST:PORT plan REQUEST.json   prints the PlanResponse
    parapath_client.py --server HOST:PORT health [--service NAME]
    parapath_client.py --server HOST:PORT services            lists services (reflection)

Run it with Debian's /usr/bin/python3 (packages python3-grpcio and
python3-protobuf); nothing else is needed. The generated stubs are not in the
source tree: the build writes them to build/python/ (client/python/CMakeLists.txt):

    parapath/v1/*_pb2.py, planner_pb2_grpc.py   from proto/ (include root proto/)
    grpc_std/health/v1/health_pb2*.py           from /usr/share/grpc-proto
    grpc_std/reflection/v1alpha/reflection_pb2*.py

The grpc-proto files are generated under the package name grpc_std rather than
grpc, so that they do not shadow the grpc package itself. The stubs folder is
--stubs DIR, else $PARAPATH_PYTHON_STUBS, else <repo>/build/python.

As a module: call load_stubs(folder) once, then plan(), check_health() and
list_services() take a grpc.Channel; insecure_channel(address) makes one with
SERVICE_CONFIG, which retries every parapath.v1.Planner call that ends
UNAVAILABLE (a replica behind a load balancer that died or is draining) up to
5 attempts with backoff from 0.05 s to 1 s, as the C++ client library does
(client/planner_client.h, kRetryServiceConfig). All Planner calls are
idempotent, so retrying them is safe. Output and exit codes follow the C++
`parapath` CLI: JSON with the proto field names (primitive fields printed even
when zero); exit 0 when answered (FOUND and NO_PARABOLIC_PATH alike), 2 for bad
input (INVALID_ARGUMENT, OUT_OF_RANGE, RESOURCE_EXHAUSTED, a file that is not a
PlanRequest), 1 otherwise. A health status other than SERVING exits 1.
"""

import argparse
import importlib
import json
import os
import sys

import grpc
from google.protobuf import json_format

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_STUBS = os.path.join(REPO_ROOT, "build", "python")
STUBS_ENV = "PARAPATH_PYTHON_STUBS"

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_BAD_INPUT = 2
_BAD_INPUT_CODES = (
    grpc.StatusCode.INVALID_ARGUMENT,
    grpc.StatusCode.OUT_OF_RANGE,
    grpc.StatusCode.RESOURCE_EXHAUSTED,
)

# The channels' service config: gRPC retries UNAVAILABLE on every Planner
# method (the same JSON as the C++ client library's kRetryServiceConfig).
SERVICE_CONFIG = {
    "methodConfig": [{
        "name": [{"service": "parapath.v1.Planner"}],
        "retryPolicy": {
            "maxAttempts": 5,
            "initialBackoff": "0.05s",
            "maxBackoff": "1s",
            "backoffMultiplier": 2,
            "retryableStatusCodes": ["UNAVAILABLE"],
        },
    }],
}
CHANNEL_OPTIONS = (
    ("grpc.service_config", json.dumps(SERVICE_CONFIG)),
    ("grpc.enable_retries", 1),
)

# The generated modules, filled by load_stubs().
plan_pb2 = None
planner_pb2_grpc = None
health_pb2 = None
health_pb2_grpc = None
reflection_pb2 = None
reflection_pb2_grpc = None


class StubsNotFound(RuntimeError):
    """The stubs folder does not hold the generated modules."""


def default_stubs_dir():
    """--stubs's default: $PARAPATH_PYTHON_STUBS, else <repo>/build/python."""
    return os.environ.get(STUBS_ENV) or DEFAULT_STUBS


def load_stubs(stubs_dir=None):
    """Puts stubs_dir (default: default_stubs_dir()) first on sys.path and
    imports the generated modules. Raises StubsNotFound when they are missing."""
    global plan_pb2, planner_pb2_grpc, health_pb2, health_pb2_grpc
    global reflection_pb2, reflection_pb2_grpc
    stubs_dir = os.path.abspath(stubs_dir or default_stubs_dir())
    marker = os.path.join(stubs_dir, "parapath", "v1", "planner_pb2_grpc.py")
    if not os.path.isfile(marker):
        raise StubsNotFound(
            f"no generated stubs in {stubs_dir} (missing {marker}); build them with "
            f"`make -C build parapath_python_stubs` or pass --stubs / ${STUBS_ENV}")
    if stubs_dir not in sys.path:
        sys.path.insert(0, stubs_dir)
    plan_pb2 = importlib.import_module("parapath.v1.plan_pb2")
    planner_pb2_grpc = importlib.import_module("parapath.v1.planner_pb2_grpc")
    health_pb2 = importlib.import_module("grpc_std.health.v1.health_pb2")
    health_pb2_grpc = importlib.import_module("grpc_std.health.v1.health_pb2_grpc")
    reflection_pb2 = importlib.import_module("grpc_std.reflection.v1alpha.reflection_pb2")
    reflection_pb2_grpc = importlib.import_module(
        "grpc_std.reflection.v1alpha.reflection_pb2_grpc")


def insecure_channel(address):
    """A plaintext channel to address ("HOST:PORT" or a gRPC target such as
    "dns:///parapath-headless:50051") with CHANNEL_OPTIONS (the retry policy)."""
    return grpc.insecure_channel(address, options=CHANNEL_OPTIONS)


def read_request(path):
    """Reads a PlanRequest from a JSON file (proto or lowerCamelCase names).
    Raises OSError, or json_format.ParseError naming the file."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    request = plan_pb2.PlanRequest()
    try:
        json_format.Parse(text, request)
    except json_format.ParseError as e:
        raise json_format.ParseError(f"{path}: not a valid parapath.v1.PlanRequest "
                                     f"in JSON: {e}") from None
    return request


def to_json(message):
    """The message as JSON with the proto field names, as the C++ CLI prints it."""
    return json_format.MessageToJson(message, preserving_proto_field_name=True,
                                     including_default_value_fields=True, indent=1)


def plan(channel, request, timeout=None):
    """Calls Planner.PlanPath; returns the PlanResponse or raises grpc.RpcError."""
    return planner_pb2_grpc.PlannerStub(channel).PlanPath(request, timeout=timeout)


def check_health(channel, service="", timeout=None):
    """Calls grpc.health.v1.Health.Check; returns the status name, e.g. "SERVING"."""
    response = health_pb2_grpc.HealthStub(channel).Check(
        health_pb2.HealthCheckRequest(service=service), timeout=timeout)
    return health_pb2.HealthCheckResponse.ServingStatus.Name(response.status)


def list_services(channel, timeout=None):
    """Lists the server's services through reflection v1alpha, sorted."""
    stub = reflection_pb2_grpc.ServerReflectionStub(channel)
    requests = iter([reflection_pb2.ServerReflectionRequest(list_services="")])
    names = []
    for response in stub.ServerReflectionInfo(requests, timeout=timeout):
        if response.HasField("error_response"):
            raise RuntimeError("reflection: " + response.error_response.error_message)
        names.extend(s.name for s in response.list_services_response.service)
    return sorted(names)


def _parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="parapath_client.py",
        description="Sample Python client of the parapath.v1.Planner gRPC service.")
    parser.add_argument("--server", required=True, metavar="HOST:PORT",
                        help="address of a parapath_server")
    parser.add_argument("--stubs", default=None, metavar="DIR",
                        help=f"folder of the generated stubs (default: ${STUBS_ENV}, "
                             f"else {DEFAULT_STUBS})")
    parser.add_argument("--timeout", type=float, default=30.0, metavar="SECONDS",
                        help="deadline of each call (default: %(default)s)")
    commands = parser.add_subparsers(dest="command", required=True)
    plan_cmd = commands.add_parser("plan", help="plan one request; print the PlanResponse")
    plan_cmd.add_argument("request", metavar="REQUEST.json", help="PlanRequest JSON file")
    health_cmd = commands.add_parser("health", help="print the health status")
    health_cmd.add_argument("--service", default="",
                            help='service to check (default: "", the whole server)')
    commands.add_parser("services", help="list the services (server reflection)")
    return parser.parse_args(argv)


def main(argv=None):
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    try:
        load_stubs(args.stubs)
    except StubsNotFound as e:
        print(f"parapath_client: {e}", file=sys.stderr)
        return EXIT_ERROR
    with insecure_channel(args.server) as channel:
        try:
            if args.command == "plan":
                try:
                    request = read_request(args.request)
                except OSError as e:
                    print(f"parapath_client: {args.request}: {e.strerror}", file=sys.stderr)
                    return EXIT_ERROR
                except json_format.ParseError as e:
                    print(f"parapath_client: {e}", file=sys.stderr)
                    return EXIT_BAD_INPUT
                print(to_json(plan(channel, request, timeout=args.timeout)))
                return EXIT_OK
            if args.command == "health":
                status = check_health(channel, args.service, timeout=args.timeout)
                print(status)
                return EXIT_OK if status == "SERVING" else EXIT_ERROR
            for name in list_services(channel, timeout=args.timeout):
                print(name)
            return EXIT_OK
        except grpc.RpcError as e:
            print(f"parapath_client: {args.command} on {args.server}: {e.code().name}: "
                  f"{e.details()}", file=sys.stderr)
            return EXIT_BAD_INPUT if e.code() in _BAD_INPUT_CODES else EXIT_ERROR


if __name__ == "__main__":
    sys.exit(main())
