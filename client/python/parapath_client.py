#!/usr/bin/python3
"""A sample Python client of the parapath.v1.PlannerService gRPC service.

    parapath_client.py --server HOST:PORT plan REQUEST.json   prints the PlanPathResponse
    parapath_client.py --server HOST:PORT health [--service NAME]
    parapath_client.py --server HOST:PORT services            lists services (reflection)

Security, as the C++ CLI names it: --tls-ca CA.pem connects over TLS trusting
those CAs (--tls-cert and --tls-key add a client certificate for mutual TLS,
--tls-server-name the name the server's certificate must carry), and
--auth-token-file FILE sends the bearer token on its first line (neither blank
nor a '#' comment) with every call.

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
list_services() take a grpc.Channel (and a bearer token, token=); insecure_channel(address)
and tls_channel(address, ca, cert, key, server_name) make one with
SERVICE_CONFIG, which retries every parapath.v1.PlannerService call that ends
UNAVAILABLE (a replica behind a load balancer that died or is draining) up to
5 attempts with backoff from 0.05 s to 1 s, as the C++ client library does
(client/planner_client.h, kRetryServiceConfig). All Planner calls are
idempotent, so retrying them is safe. Output and exit codes follow the C++
`parapath` CLI: JSON with the proto field names (primitive fields printed even
when zero); exit 0 when answered (FOUND and NO_PARABOLIC_PATH alike), 2 for bad
input (INVALID_ARGUMENT, OUT_OF_RANGE, RESOURCE_EXHAUSTED, a file that is not a
PlanPathRequest), 1 otherwise. A health status other than SERVING exits 1.
"""

import argparse
import importlib
import json
import os
import re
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
        "name": [{"service": "parapath.v1.PlannerService"}],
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


def tls_channel(address, ca=None, cert=None, key=None, server_name=None):
    """A TLS channel to address with CHANNEL_OPTIONS: trusting the PEM CA
    certificates `ca` (bytes; None: the system's roots), with the client
    certificate chain `cert` and its key `key` for mutual TLS (both or neither),
    and checking the server's certificate for `server_name` when given."""
    options = list(CHANNEL_OPTIONS)
    if server_name:
        options.append(("grpc.ssl_target_name_override", server_name))
    credentials = grpc.ssl_channel_credentials(root_certificates=ca, private_key=key,
                                               certificate_chain=cert)
    return grpc.secure_channel(address, credentials, options=options)


class FlagError(Exception):
    """A security flag's file cannot be used; the message names the flag."""


def read_flag_file(flag, path):
    """The bytes of the file of `flag`, or FlagError naming the flag and path."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise FlagError(f"{flag} {path}: cannot read: {e.strerror}") from None


def read_token_file(path):
    """The bearer token of a token file: its first line that is neither blank
    nor a '#' comment, stripped (a server's token file works too)."""
    text = read_flag_file("--auth-token-file", path).decode("utf-8", "replace")
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            return line
    raise FlagError(f"--auth-token-file {path}: holds no token")


def channel_from_args(args):
    """The channel the flags ask for: TLS when any --tls-* flag is given."""
    if (args.tls_cert is None) != (args.tls_key is None):
        raise FlagError("--tls-cert and --tls-key go together (mutual TLS)")
    if args.tls_ca or args.tls_cert or args.tls_server_name:
        return tls_channel(
            args.server,
            ca=read_flag_file("--tls-ca", args.tls_ca) if args.tls_ca else None,
            cert=read_flag_file("--tls-cert", args.tls_cert) if args.tls_cert else None,
            key=read_flag_file("--tls-key", args.tls_key) if args.tls_key else None,
            server_name=args.tls_server_name)
    return insecure_channel(args.server)


def read_request(path):
    """Reads a PlanPathRequest from a JSON file (proto or lowerCamelCase names).
    Raises OSError, or json_format.ParseError naming the file."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    request = plan_pb2.PlanPathRequest()
    try:
        try:
            json_format.Parse(text, request)
        except json_format.ParseError:
            # Perhaps a file of v1's first draft (as the C++ reader, proto/json.h).
            try:
                tree = json.loads(text)
            except ValueError:
                tree = None
            if not isinstance(tree, dict) or not upgrade_draft(request.DESCRIPTOR, tree):
                raise
            request.Clear()
            json_format.ParseDict(tree, request)
    except json_format.ParseError as e:
        raise json_format.ParseError(f"{path}: not a valid parapath.v1.PlanPathRequest "
                                     f"in JSON: {e}") from None
    return request


def _enum_prefix(enum_type):
    """"PlanStatus" -> "PLAN_STATUS_": the prefix of the type's value names."""
    return re.sub(r"(?<!^)(?=[A-Z])", "_", enum_type.name).upper() + "_"


def _field_of(descriptor, key):
    """The field a JSON key names: its proto name or its JSON name."""
    field = descriptor.fields_by_name.get(key)
    if field is None:
        field = next((f for f in descriptor.fields if f.json_name == key), None)
    return field


def _upgrade_value(field, value):
    if field.enum_type is not None and isinstance(value, str):
        if value not in field.enum_type.values_by_name:
            name = _enum_prefix(field.enum_type) + value
            if name in field.enum_type.values_by_name:
                return name, True
        return value, False
    if field.message_type is not None and isinstance(value, dict):
        return value, upgrade_draft(field.message_type, value)
    return value, False


def upgrade_draft(descriptor, obj):
    """Rewrites a JSON object of v1's first draft into the current form, in
    place, as the C++ reader does (proto/json.h): enum values without their
    type's prefix ("SHORTEST" -> "OBJECTIVE_SHORTEST"), and the flat 3D
    options read into PlanOptions3.plan. Returns whether anything changed."""
    changed = False
    plan_field = descriptor.fields_by_name.get("plan")
    if plan_field is not None and plan_field.message_type is not None:
        moved = [k for k in obj if _field_of(descriptor, k) is None
                 and _field_of(plan_field.message_type, k) is not None]
        if moved:
            inner = obj.setdefault("plan", {})
            for key in moved:
                inner.setdefault(key, obj.pop(key))
            changed = True
    for key, value in list(obj.items()):
        field = _field_of(descriptor, key)
        if field is None:
            continue
        if isinstance(value, list):
            for i, element in enumerate(value):
                value[i], c = _upgrade_value(field, element)
                changed |= c
        else:
            obj[key], c = _upgrade_value(field, value)
            changed |= c
    return changed


def to_json(message):
    """The message as JSON with the proto field names, as the C++ CLI prints it."""
    return json_format.MessageToJson(message, preserving_proto_field_name=True,
                                     including_default_value_fields=True, indent=1)


def token_metadata(token):
    """Call metadata carrying a bearer token (None: no metadata)."""
    return (("authorization", "Bearer " + token),) if token else None


def plan(channel, request, timeout=None, token=None):
    """Calls PlannerService.PlanPath; returns the PlanPathResponse or raises grpc.RpcError."""
    return planner_pb2_grpc.PlannerServiceStub(channel).PlanPath(
        request, timeout=timeout, metadata=token_metadata(token))


def check_health(channel, service="", timeout=None, token=None):
    """Calls grpc.health.v1.Health.Check; returns the status name, e.g. "SERVING"."""
    response = health_pb2_grpc.HealthStub(channel).Check(
        health_pb2.HealthCheckRequest(service=service), timeout=timeout,
        metadata=token_metadata(token))
    return health_pb2.HealthCheckResponse.ServingStatus.Name(response.status)


def list_services(channel, timeout=None, token=None):
    """Lists the server's services through reflection v1alpha, sorted."""
    stub = reflection_pb2_grpc.ServerReflectionStub(channel)
    requests = iter([reflection_pb2.ServerReflectionRequest(list_services="")])
    names = []
    for response in stub.ServerReflectionInfo(requests, timeout=timeout,
                                              metadata=token_metadata(token)):
        if response.HasField("error_response"):
            raise RuntimeError("reflection: " + response.error_response.error_message)
        names.extend(s.name for s in response.list_services_response.service)
    return sorted(names)


def _parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="parapath_client.py",
        description="Sample Python client of the parapath.v1.PlannerService gRPC service.")
    parser.add_argument("--server", required=True, metavar="HOST:PORT",
                        help="address of a parapath_server")
    parser.add_argument("--stubs", default=None, metavar="DIR",
                        help=f"folder of the generated stubs (default: ${STUBS_ENV}, "
                             f"else {DEFAULT_STUBS})")
    parser.add_argument("--timeout", type=float, default=30.0, metavar="SECONDS",
                        help="deadline of each call (default: %(default)s)")
    parser.add_argument("--tls-ca", default=None, metavar="CA.pem",
                        help="connect with TLS, trusting the CA certificates in this file")
    parser.add_argument("--tls-cert", default=None, metavar="CERT.pem",
                        help="client certificate for mutual TLS (with --tls-key)")
    parser.add_argument("--tls-key", default=None, metavar="KEY.pem",
                        help="private key of --tls-cert")
    parser.add_argument("--tls-server-name", default=None, metavar="NAME",
                        help="name the server's certificate must carry (implies TLS)")
    parser.add_argument("--auth-token-file", default=None, metavar="FILE",
                        help="send the bearer token in this file with every call")
    commands = parser.add_subparsers(dest="command", required=True)
    plan_cmd = commands.add_parser("plan", help="plan one request; print the PlanPathResponse")
    plan_cmd.add_argument("request", metavar="REQUEST.json", help="PlanPathRequest JSON file")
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
    try:
        token = read_token_file(args.auth_token_file) if args.auth_token_file else None
        channel = channel_from_args(args)
    except FlagError as e:
        print(f"parapath_client: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    with channel:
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
                print(to_json(plan(channel, request, timeout=args.timeout, token=token)))
                return EXIT_OK
            if args.command == "health":
                status = check_health(channel, args.service, timeout=args.timeout,
                                      token=token)
                print(status)
                return EXIT_OK if status == "SERVING" else EXIT_ERROR
            for name in list_services(channel, timeout=args.timeout, token=token):
                print(name)
            return EXIT_OK
        except grpc.RpcError as e:
            print(f"parapath_client: {args.command} on {args.server}: {e.code().name}: "
                  f"{e.details()}", file=sys.stderr)
            return EXIT_BAD_INPUT if e.code() in _BAD_INPUT_CODES else EXIT_ERROR


if __name__ == "__main__":
    sys.exit(main())
