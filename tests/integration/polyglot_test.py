#!/usr/bin/python3
"""The sample clients against a real parapath_server (port 0, a child process).

    polyglot_test.py --client python|node|buf --cli build/parapath
        --server-bin build/parapath_server --stubs build/python --repo REPO
        [--node NODE] [--buf BUF]

For each of examples/{two_boxes,walls,blocked}.request.json the chosen client
calls PlannerService.PlanPath and must print the same PlanPathResponse as the
embedded CLI (`parapath plan FILE`), apart from the PlanStats timings
(map_seconds, select_seconds); the Python and Node clients must also read the
walls example written in the API's first draft ("objective": "SAFEST") as the
example itself:
  python  client/python/parapath_client.py plan, then `services` and `health`;
  node    client/node/client.js plan, then `health`;
  buf     `buf curl` through server reflection, then `buf curl --list-services`.
The services seen through reflection must include parapath.v1.PlannerService,
grpc.health.v1.Health and grpc.reflection.v1alpha.ServerReflection.

Python and Node then talk to a second server with TLS (--tls-cert, --tls-key)
and a bearer token (--auth-token-file), certificates made here with openssl:
with --tls-ca and --auth-token-file the plan must equal the CLI's; without the
token it must fail UNAUTHENTICATED; trusting another CA it must fail.

Each output is normalised through the Python stubs (json_format.Parse accepts
proto and lowerCamelCase names, 64-bit integers as strings and null, the forms
buf curl and proto-loader print) and compared field by field, doubles to a
1e-12 (they
are bit-identical in practice; the log says which). Python and Node must also print the proto field names.

Exit codes for CTest: 0 passed, 1 failed, 77 skipped (a tool is missing; the
message says which and how to get it).
"""

import argparse
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading

EXIT_FAIL = 1
EXIT_SKIP = 77
EXAMPLES = ("two_boxes", "walls", "blocked")
EXPECTED_STATUS = {"two_boxes": "PLAN_STATUS_FOUND", "walls": "PLAN_STATUS_FOUND",
                   "blocked": "PLAN_STATUS_NO_PARABOLIC_PATH"}
SERVICES = ("parapath.v1.PlannerService", "grpc.health.v1.Health",
            "grpc.reflection.v1alpha.ServerReflection")
TIMING_FIELDS = ("map_seconds", "select_seconds")
CALL_TIMEOUT_S = 30


class Skip(Exception):
    pass


class Failure(Exception):
    pass


def run(argv, what):
    """Runs argv; returns its stdout. Raises Failure on a non-zero exit."""
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=CALL_TIMEOUT_S)
    if proc.returncode != 0:
        raise Failure(f"{what}: exit {proc.returncode}\n  command: {' '.join(argv)}\n"
                      f"  stderr: {proc.stderr.strip()}")
    return proc.stdout


class Server:
    """parapath_server --listen 127.0.0.1:0 as a child; .address once serving."""

    def __init__(self, binary, extra=()):
        self.log = tempfile.TemporaryFile(mode="w+")
        self.proc = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0", "--threads", "2", "--log-level", "warn",
             "--shutdown-grace-ms", "2000", *extra],
            stdout=subprocess.PIPE, stderr=self.log, text=True)
        found = []

        def read_stdout():
            for line in self.proc.stdout:
                m = re.match(r"parapath_server listening on (\S+:\d+)$", line.strip())
                if m and not found:
                    found.append(m.group(1))
                    return

        reader = threading.Thread(target=read_stdout, daemon=True)
        reader.start()
        reader.join(timeout=10)
        if not found:
            self.proc.kill()
            self.proc.wait()
            self.log.seek(0)
            raise Failure(f"parapath_server did not print its address: {self.log.read()}")
        self.address = found[0]

    def stop(self):
        """SIGTERM; returns the exit code (0 is a clean stop)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return None


# --- Normalising and comparing PlanPathResponse JSON -------------------------------

def proto_field_names(descriptor):
    """Every field name of the message type and the types it contains."""
    names, seen, todo = set(), set(), [descriptor]
    while todo:
        d = todo.pop()
        if d.full_name in seen:
            continue
        seen.add(d.full_name)
        for f in d.fields:
            names.add(f.name)
            if f.message_type is not None:
                todo.append(f.message_type)
    return names


def keys_of(value):
    if isinstance(value, dict):
        for k, v in value.items():
            yield k
            yield from keys_of(v)
    elif isinstance(value, list):
        for v in value:
            yield from keys_of(v)


def normalise(text, stubs, what):
    """The PlanPathResponse printed as `text` (any JSON form), as a dict with proto
    field names and every primitive field, without the timing fields."""
    from google.protobuf import json_format
    response = stubs.PlanPathResponse()
    try:
        json_format.Parse(text, response)
    except json_format.ParseError as e:
        raise Failure(f"{what}: not a PlanPathResponse in JSON: {e}\n{text}") from None
    d = json_format.MessageToDict(response, preserving_proto_field_name=True,
                                  including_default_value_fields=True)
    for field in TIMING_FIELDS:
        d.get("stats", {}).pop(field, None)
    return d


def differences(want, got, where=""):
    """Paths where got differs from want; doubles to a 1e-12 (they
are bit-identical in practice; the log says which)."""
    if isinstance(want, dict) and isinstance(got, dict):
        out = []
        for k in sorted(set(want) | set(got)):
            if k not in got or k not in want:
                out.append(f"{where}.{k}: only in {'reference' if k in want else 'client'}")
            else:
                out.extend(differences(want[k], got[k], f"{where}.{k}"))
        return out
    if isinstance(want, list) and isinstance(got, list):
        if len(want) != len(got):
            return [f"{where}: {len(got)} items, want {len(want)}"]
        return [d for i, (a, b) in enumerate(zip(want, got))
                for d in differences(a, b, f"{where}[{i}]")]
    if isinstance(want, float) or isinstance(got, float):
        if (isinstance(want, (int, float)) and isinstance(got, (int, float))
                and math.isclose(want, got, rel_tol=1e-12, abs_tol=1e-12)):
            return []
        return [f"{where}: {got!r}, want {want!r}"]
    return [] if want == got else [f"{where}: {got!r}, want {want!r}"]


# --- The clients ----------------------------------------------------------------

def python_plan(args, address, request):
    return run([sys.executable, os.path.join(args.repo, "client/python/parapath_client.py"),
                "--stubs", args.stubs, "--server", address, "plan", request],
               "python client plan")


def node_plan(args, address, request):
    return run([args.node, os.path.join(args.repo, "client/node/client.js"),
                "--server", address, "plan", request], "node client plan")


def client_argv(args, address, *rest):
    """The Python or Node sample's command line (security flags in `rest`)."""
    if args.client == "python":
        return [sys.executable, os.path.join(args.repo, "client/python/parapath_client.py"),
                "--stubs", args.stubs, "--server", address, *rest]
    return [args.node, os.path.join(args.repo, "client/node/client.js"), "--server", address,
            *rest]


def make_certificates(folder):
    """ca.pem, other_ca.pem, and server.pem/server.key signed by ca for
    localhost and 127.0.0.1, made with the openssl program; and token.txt."""
    def openssl(*argv):
        run(["openssl", *argv], "openssl " + argv[0])

    for ca in ("ca", "other_ca"):
        openssl("req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
                "-nodes", "-days", "1", "-keyout", os.path.join(folder, ca + ".key"),
                "-out", os.path.join(folder, ca + ".pem"), "-subj", "/CN=parapath-test-" + ca,
                "-addext", "basicConstraints=critical,CA:TRUE",
                "-addext", "keyUsage=critical,keyCertSign,cRLSign")
    with open(os.path.join(folder, "server.ext"), "w", encoding="utf-8") as f:
        f.write("subjectAltName=DNS:localhost,IP:127.0.0.1\nextendedKeyUsage=serverAuth\n")
    openssl("req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
            "-keyout", os.path.join(folder, "server.key"),
            "-out", os.path.join(folder, "server.csr"), "-subj", "/CN=parapath-test-server")
    openssl("x509", "-req", "-days", "1", "-in", os.path.join(folder, "server.csr"),
            "-CA", os.path.join(folder, "ca.pem"), "-CAkey", os.path.join(folder, "ca.key"),
            "-CAcreateserial", "-out", os.path.join(folder, "server.pem"),
            "-extfile", os.path.join(folder, "server.ext"))
    with open(os.path.join(folder, "token.txt"), "w", encoding="utf-8") as f:
        f.write("# polyglot test token\npolyglot-test-token-0123456789abcdef\n")


def secure_test(args, stubs):
    """The sample against a TLS server that wants a bearer token."""
    failures = []
    if not shutil.which("openssl"):
        print("SKIP secure part: no `openssl` on PATH (scripts/install-deps.sh installs it)")
        return failures
    folder = tempfile.mkdtemp(prefix="parapath-polyglot-")
    try:
        make_certificates(folder)
        at = lambda name: os.path.join(folder, name)  # noqa: E731
        server = Server(args.server_bin, ("--tls-cert", at("server.pem"),
                                          "--tls-key", at("server.key"),
                                          "--auth-token-file", at("token.txt")))
        try:
            address = server.address
            request = os.path.join(args.repo, "examples", "two_boxes.request.json")
            want = normalise(run([args.cli, "plan", request], "parapath plan"), stubs,
                             "parapath plan two_boxes")
            tls = ("--tls-ca", at("ca.pem"))
            token = ("--auth-token-file", at("token.txt"))
            got = normalise(run(client_argv(args, address, *tls, *token, "plan", request),
                                f"{args.client} client plan over TLS with a token"),
                            stubs, f"{args.client} two_boxes over TLS")
            diff = differences(want, got)
            if diff:
                failures.append(f"{args.client} over TLS with a token differs from "
                                f"`parapath plan`:\n    " + "\n    ".join(diff))
            else:
                print(f"ok   {args.client} PlanPath over TLS with a bearer token: "
                      f"{got['status']}, the same as parapath plan")
            for what, flags, expect in (
                    ("without the token", tls, "UNAUTHENTICATED"),
                    ("trusting another CA", ("--tls-ca", at("other_ca.pem"), *token),
                     "UNAVAILABLE")):
                proc = subprocess.run(client_argv(args, address, *flags, "plan", request),
                                      capture_output=True, text=True,
                                      timeout=CALL_TIMEOUT_S)
                if proc.returncode == 0 or expect not in proc.stderr:
                    failures.append(f"{args.client} {what}: exit {proc.returncode}, stderr "
                                    f"{proc.stderr.strip()!r}; want a failure with {expect}")
                else:
                    print(f"ok   {args.client} {what}: refused ({expect})")
        finally:
            code = server.stop()
        if code != 0:
            failures.append(f"TLS parapath_server exited {code} on SIGTERM, want 0")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return failures


def buf_curl(args, address, *rest):
    return run([args.buf, "curl", "--protocol", "grpc", "--http2-prior-knowledge", *rest,
                f"http://{address}" if "--list-services" in rest else
                f"http://{address}/parapath.v1.PlannerService/PlanPath"], "buf curl")


def buf_plan(args, address, request):
    return buf_curl(args, address, "-d", "@" + request)


def check_tools(args):
    """Raises Skip when what the chosen client needs is missing."""
    if not os.path.isfile(os.path.join(args.stubs, "parapath", "v1", "plan_pb2.py")):
        raise Skip(f"no Python stubs in {args.stubs} (target parapath_python_stubs; needs "
                   "grpc_python_plugin from Debian's protobuf-compiler-grpc)")
    if args.client in ("node", "buf"):
        node = args.node if args.node and os.path.isfile(args.node) else shutil.which("node")
        if not node:
            raise Skip("no `node` on PATH (scripts/install-deps.sh installs Debian's "
                       "nodejs and npm when none is found)")
        args.node = node
        # The buf npm package's bin is a `#!/usr/bin/env node` launcher.
        os.environ["PATH"] = os.path.dirname(node) + os.pathsep + os.environ.get("PATH", "")
    if args.client == "node":
        module = os.path.join(args.repo, "client/node/node_modules/@grpc/grpc-js")
        if not os.path.isdir(module):
            raise Skip(f"{module} is missing: run scripts/install-node-deps.sh "
                       "(npm ci in client/node)")
    if args.client == "buf":
        if not args.buf or not os.path.exists(args.buf):
            raise Skip(f"no buf at {args.buf}: run scripts/install-node-deps.sh "
                       "(npm ci in tools/buf)")


def test(args, stubs):
    plan = {"python": python_plan, "node": node_plan, "buf": buf_plan}[args.client]
    proto_names = proto_field_names(stubs.PlanPathResponse.DESCRIPTOR)
    failures = []
    server = Server(args.server_bin)
    try:
        address = server.address
        print(f"parapath_server listening on {address}")
        for name in EXAMPLES:
            request = os.path.join(args.repo, "examples", f"{name}.request.json")
            want = normalise(run([args.cli, "plan", request], "parapath plan"), stubs,
                             f"parapath plan {name}")
            if want.get("status") != EXPECTED_STATUS[name]:
                failures.append(f"{name}: the CLI says {want.get('status')}, "
                                f"want {EXPECTED_STATUS[name]}")
            text = plan(args, address, request)
            if args.client in ("python", "node"):
                wrong = sorted(set(keys_of(json.loads(text))) - proto_names)
                if wrong:
                    failures.append(f"{name}: {args.client} printed keys that are not proto "
                                    f"field names: {wrong}")
            got = normalise(text, stubs, f"{args.client} {name}")
            diff = differences(want, got)
            if diff:
                failures.append(f"{name}: {args.client} differs from `parapath plan`:\n    "
                                + "\n    ".join(diff))
            else:
                exact = "bit for bit" if got == want else "to 1e-12"
                print(f"ok   {args.client} PlanPath {name}: {got['status']}, the same as "
                      f"parapath plan ({exact})")

        if args.client in ("python", "node"):
            # A request file of the API's first draft (enum values without their
            # prefix, as the shared scenes have them) reads as the current one.
            example = os.path.join(args.repo, "examples", "walls.request.json")
            with open(example, encoding="utf-8") as f:
                draft_text = f.read().replace('"OBJECTIVE_SAFEST"', '"SAFEST"')
            if '"SAFEST"' not in draft_text:
                failures.append(f"{example}: no OBJECTIVE_SAFEST to write in draft form")
            with tempfile.NamedTemporaryFile("w", suffix=".request.json",
                                             delete=False) as draft:
                draft.write(draft_text)
            try:
                want = normalise(run([args.cli, "plan", example], "parapath plan"), stubs,
                                 "parapath plan walls")
                got = normalise(plan(args, address, draft.name), stubs,
                                f"{args.client} walls in draft form")
            finally:
                os.unlink(draft.name)
            diff = differences(want, got)
            if diff:
                failures.append(f"walls in draft form: {args.client} differs from "
                                "`parapath plan` of the example:\n    " + "\n    ".join(diff))
            else:
                print(f"ok   {args.client} PlanPath walls in draft form (\"SAFEST\"): "
                      f"{got['status']}, the same as the example")

        if args.client in ("python", "buf"):
            if args.client == "python":
                listed = run([sys.executable,
                              os.path.join(args.repo, "client/python/parapath_client.py"),
                              "--stubs", args.stubs, "--server", address, "services"],
                             "python client services")
            else:
                listed = buf_curl(args, address, "--list-services")
            services = listed.split()
            missing = [s for s in SERVICES if s not in services]
            if missing:
                failures.append(f"{args.client} reflection lists {services}, missing {missing}")
            else:
                print(f"ok   {args.client} reflection lists {', '.join(services)}")

        if args.client in ("python", "node"):
            if args.client == "python":
                argv = [sys.executable,
                        os.path.join(args.repo, "client/python/parapath_client.py"),
                        "--stubs", args.stubs, "--server", address, "health"]
            else:
                argv = [args.node, os.path.join(args.repo, "client/node/client.js"),
                        "--server", address, "health"]
            status = run(argv, f"{args.client} client health").strip()
            if status != "SERVING":
                failures.append(f"{args.client} health: {status!r}, want SERVING")
            else:
                print(f"ok   {args.client} health: SERVING")
    finally:
        code = server.stop()
    if code != 0:
        failures.append(f"parapath_server exited {code} on SIGTERM, want 0")
    if args.client in ("python", "node"):
        failures.extend(secure_test(args, stubs))
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--client", required=True, choices=("python", "node", "buf"))
    parser.add_argument("--cli", required=True, help="build/parapath")
    parser.add_argument("--server-bin", required=True, help="build/parapath_server")
    parser.add_argument("--stubs", required=True, help="build/python")
    parser.add_argument("--repo", required=True, help="the source tree")
    parser.add_argument("--node", default="", help="node (default: the one on PATH)")
    parser.add_argument("--buf", default="", help="tools/buf/node_modules/.bin/buf")
    args = parser.parse_args()
    try:
        check_tools(args)
    except Skip as e:
        print(f"SKIP polyglot {args.client}: {e}")
        return EXIT_SKIP
    sys.path.insert(0, os.path.abspath(args.stubs))
    from parapath.v1 import plan_pb2
    try:
        failures = test(args, plan_pb2)
    except Failure as e:
        failures = [str(e)]
    for f in failures:
        print(f"FAIL {f}")
    return EXIT_FAIL if failures else 0


if __name__ == "__main__":
    sys.exit(main())
