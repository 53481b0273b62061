#!/usr/bin/env node
// A sample Node.js client of the parapath.v1.PlannerService gRPC service.
//
//   node client/node/client.js --server HOST:PORT plan REQUEST.json   prints the PlanPathResponse
//   node client/node/client.js --server HOST:PORT health [--service NAME]
//
// Security, as the C++ CLI names it: --tls-ca CA.pem connects over TLS
// trusting those CAs (--tls-cert and --tls-key add a client certificate for
// mutual TLS, --tls-server-name the name the server's certificate must carry),
// and --auth-token-file FILE sends the bearer token on its first line (neither
// blank nor a '#' comment) with every call.
//
// Install its two packages first (pinned in package.json and package-lock.json):
// `npm ci` in client/node/, which scripts/install-node-deps.sh does. There is
// no code generation: @grpc/proto-loader reads the protos at start-up from
// <repo>/proto (so the files are "parapath/v1/<name>.proto", as in C++ and
// Python) and /usr/share/grpc-proto (grpc/health/v1/health.proto); set
// PARAPATH_GRPC_PROTO to use another grpc-proto folder.
//
// Output and exit codes follow the C++ `parapath` CLI: JSON with the proto
// field names (keepCase; enums as names, 64-bit integers as strings, unset
// message fields as null); exit 0 when answered (FOUND and NO_PARABOLIC_PATH
// alike), 2 for bad input (INVALID_ARGUMENT, OUT_OF_RANGE, RESOURCE_EXHAUSTED,
// a file that is not JSON or names an unknown field), 1 otherwise. A health status other than SERVING
// exits 1.
//
// Channels carry SERVICE_CONFIG (CHANNEL_OPTIONS): grpc-js retries every
// parapath.v1.PlannerService call that ends UNAVAILABLE (a replica behind a load
// balancer that died or is draining) up to 5 attempts with backoff from
// 0.05 s to 1 s, the same policy as the C++ client library's
// kRetryServiceConfig. All PlannerService calls are idempotent.
//
// As a module: readRequest(), plan(), checkHealth(), connectionFrom().

'use strict';

const fs = require('fs');
const path = require('path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');

const REPO_ROOT = path.resolve(__dirname, '..', '..');
const PROTO_ROOT = path.join(REPO_ROOT, 'proto');
const GRPC_PROTO_ROOT = process.env.PARAPATH_GRPC_PROTO || '/usr/share/grpc-proto';
// google/rpc/status.proto (PlanBatchResponse.error): Debian's
// golang-github-gogo-googleapis-dev, as in proto/CMakeLists.txt.
const GOOGLEAPIS_ROOT =
  process.env.PARAPATH_GOOGLEAPIS || '/usr/share/gocode/src/github.com/gogo/googleapis';

const EXIT_OK = 0;
const EXIT_ERROR = 1;
const EXIT_BAD_INPUT = 2;
const BAD_INPUT_CODES = new Set([
  grpc.status.INVALID_ARGUMENT,
  grpc.status.OUT_OF_RANGE,
  grpc.status.RESOURCE_EXHAUSTED,
]);

// The channels' service config: retry UNAVAILABLE on every PlannerService method.
const SERVICE_CONFIG = {
  methodConfig: [{
    name: [{ service: 'parapath.v1.PlannerService' }],
    retryPolicy: {
      maxAttempts: 5,
      initialBackoff: '0.05s',
      maxBackoff: '1s',
      backoffMultiplier: 2,
      retryableStatusCodes: ['UNAVAILABLE'],
    },
  }],
};
const CHANNEL_OPTIONS = {
  'grpc.service_config': JSON.stringify(SERVICE_CONFIG),
  'grpc.enable_retries': 1,
};

// The same options for every file: proto field names, and values as the
// protobuf JSON mapping prints them.
const LOADER_OPTIONS = {
  keepCase: true,
  longs: String,
  enums: String,
  defaults: true,
  oneofs: true,
  includeDirs: [PROTO_ROOT, GRPC_PROTO_ROOT, GOOGLEAPIS_ROOT],
};

// Input problems (exit 2), as opposed to I/O and transport errors.
const definitions = new Map();

// The package definition of a .proto file under the include dirs, loaded once.
function definitionOf(file) {
  if (!definitions.has(file)) definitions.set(file, protoLoader.loadSync(file, LOADER_OPTIONS));
  return definitions.get(file);
}

// The client constructor of parapath.v1.PlannerService.
function loadPlanner() {
  return grpc.loadPackageDefinition(definitionOf('parapath/v1/planner.proto')).parapath.v1.PlannerService;
}

// The PlanPathRequest in a JSON file, with proto field names (toProtoNames).
// Throws InputError for a file that is not JSON or has an unknown field.
function readRequest(file) {
  const text = fs.readFileSync(file, 'utf8');
  let json;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw new InputError(`${file}: not JSON: ${e.message}`);
  }
  try {
    return toProtoNames(definitionOf('parapath/v1/planner.proto'), 'parapath.v1.PlanPathRequest', json, '');
  } catch (e) {
    if (e instanceof InputError) e.message = `${file}: ${e.message}`;
    throw e;
  }
}

// The client constructor of grpc.health.v1.Health.
function loadHealth() {
  return grpc.loadPackageDefinition(definitionOf('grpc/health/v1/health.proto')).grpc.health.v1.Health;
}

function deadline(timeoutSeconds) {
  return new Date(Date.now() + timeoutSeconds * 1000);
}

// How calls reach the server: channel credentials, channel options and call
// metadata. From the security flags (fields tlsCa, tlsCert, tlsKey,
// tlsServerName, authTokenFile: file paths and a name, or null); none given:
// plaintext, no metadata. A file that cannot be read, a token file without a
// token, or a certificate without its key is an InputError naming the flag.
function connectionFrom(flags = {}) {
  const read = (flag, file) => {
    try {
      return fs.readFileSync(file);
    } catch (e) {
      throw new InputError(`${flag} ${file}: cannot read: ${e.message}`);
    }
  };
  if (!flags.tlsCert !== !flags.tlsKey) {
    throw new InputError('--tls-cert and --tls-key go together (mutual TLS)');
  }
  const options = { ...CHANNEL_OPTIONS };
  let credentials = grpc.credentials.createInsecure();
  if (flags.tlsCa || flags.tlsCert || flags.tlsServerName) {
    credentials = grpc.credentials.createSsl(
      flags.tlsCa ? read('--tls-ca', flags.tlsCa) : null,
      flags.tlsKey ? read('--tls-key', flags.tlsKey) : null,
      flags.tlsCert ? read('--tls-cert', flags.tlsCert) : null);
    if (flags.tlsServerName) options['grpc.ssl_target_name_override'] = flags.tlsServerName;
  }
  const metadata = new grpc.Metadata();
  if (flags.authTokenFile) {
    const text = read('--auth-token-file', flags.authTokenFile).toString('utf8');
    const token = text.split(/\r?\n/).map((l) => l.trim()).find((l) => l && !l.startsWith('#'));
    if (!token) throw new InputError(`--auth-token-file ${flags.authTokenFile}: holds no token`);
    metadata.set('authorization', `Bearer ${token}`);
  }
  return { credentials, options, metadata };
}

// Calls PlannerService.PlanPath with a request object (proto or lowerCamelCase field
// names, as the JSON files have them); resolves to the PlanPathResponse object.
function plan(address, request, timeoutSeconds = 30, connection = connectionFrom()) {
  const PlannerService = loadPlanner();
  const client = new PlannerService(address, connection.credentials, connection.options);
  return new Promise((resolve, reject) => {
    client.PlanPath(request, connection.metadata, { deadline: deadline(timeoutSeconds) },
      (err, response) => {
        client.close();
        if (err) reject(err);
        else resolve(response);
      });
  });
}

// Calls grpc.health.v1.Health.Check; resolves to the status name, e.g. "SERVING".
function checkHealth(address, service = '', timeoutSeconds = 30, connection = connectionFrom()) {
  const Health = loadHealth();
  const client = new Health(address, connection.credentials, connection.options);
  return new Promise((resolve, reject) => {
    client.Check({ service }, connection.metadata, { deadline: deadline(timeoutSeconds) },
      (err, response) => {
        client.close();
        if (err) reject(err);
        else resolve(response.status);
      });
  });
}

// With keepCase, protobuf.js knows a field only by its proto name and drops
// any other key silently. The protobuf JSON mapping also accepts the
// lowerCamelCase names (docs/design.md section 3: read JSON accepts both forms), so
// this turns a request read from JSON into proto names, walking the message
// types of the package definition, and rejects keys that are no field, as the
// C++ CLI does ("options.objectiv: no field of parapath.v1.PlanOptions").
// It also reads the forms of v1's first draft, as the C++ reader does
// (proto/json.h): enum values without their type's prefix ("SHORTEST" for
// OBJECTIVE_SHORTEST) and the flat 3D options (read into PlanOptions3.plan).
function toProtoNames(definition, typeName, value, where) {
  if (value === null || typeof value !== 'object' || Array.isArray(value)) return value;
  const type = definition[typeName].type;
  const scope = typeName.slice(0, typeName.lastIndexOf('.') + 1);
  const fieldOf = (t, key) => t.field.find((f) => f.name === key || camelCase(f.name) === key);
  const typeOf = (field) => {
    const name = field.typeName.replace(/^\./, '');
    return definition[name] ? name : scope + name;
  };
  const plan = type.field.find((f) => f.name === 'plan' && f.type === 'TYPE_MESSAGE');
  if (plan) {
    const planType = definition[typeOf(plan)].type;
    const moved = Object.keys(value).filter((k) => !fieldOf(type, k) && fieldOf(planType, k));
    if (moved.length > 0) {
      value = { ...value, plan: { ...(value.plan || {}) } };
      for (const key of moved) {
        if (!(key in value.plan)) value.plan[key] = value[key];
        delete value[key];
      }
    }
  }
  const out = {};
  for (const [key, v] of Object.entries(value)) {
    const field = fieldOf(type, key);
    const at = where ? `${where}.${key}` : key;
    if (!field) throw new InputError(`${at}: no field of ${typeName}`);
    let convert = (x) => x;
    if (field.type === 'TYPE_MESSAGE') {
      const sub = typeOf(field);
      convert = (x, i) => toProtoNames(definition, sub, x, i === undefined ? at : `${at}[${i}]`);
    } else if (field.type === 'TYPE_ENUM') {
      const enumName = typeOf(field);
      const values = definition[enumName].type.value.map((e) => e.name);
      const prefix = enumName.slice(enumName.lastIndexOf('.') + 1)
        .replace(/(?!^)([A-Z])/g, '_$1').toUpperCase() + '_';
      convert = (x) => (typeof x === 'string' && !values.includes(x) &&
                        values.includes(prefix + x) ? prefix + x : x);
    }
    out[field.name] = Array.isArray(v) ? v.map(convert) : convert(v);
  }
  return out;
}

function camelCase(name) {
  return name.replace(/_([a-z0-9])/g, (_, c) => c.toUpperCase());
}

class InputError extends Error {}

const USAGE = `usage: client.js --server HOST:PORT [--timeout SECONDS] [--tls-ca CA.pem]
                 [--tls-cert CERT.pem --tls-key KEY.pem] [--tls-server-name NAME]
                 [--auth-token-file FILE] COMMAND

commands:
  plan REQUEST.json        plan one request; print the PlanPathResponse JSON
  health [--service NAME]  print the health status (default service "": the server)
`;

function parseArgs(argv) {
  const args = {
    server: null, timeout: 30, service: '', positional: [], tls: {},
  };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++i];
    };
    if (a === '--server') args.server = value();
    else if (a === '--timeout') args.timeout = Number(value());
    else if (a === '--service') args.service = value();
    else if (a === '--tls-ca') args.tls.tlsCa = value();
    else if (a === '--tls-cert') args.tls.tlsCert = value();
    else if (a === '--tls-key') args.tls.tlsKey = value();
    else if (a === '--tls-server-name') args.tls.tlsServerName = value();
    else if (a === '--auth-token-file') args.tls.authTokenFile = value();
    else if (a === '-h' || a === '--help') args.help = true;
    else if (a.startsWith('-')) throw new Error(`unknown flag ${a}`);
    else args.positional.push(a);
  }
  if (args.help) return args;
  if (!args.server) throw new Error('--server HOST:PORT is required');
  if (!(args.timeout > 0)) throw new Error('--timeout must be a positive number');
  const [command, ...rest] = args.positional;
  if (command === 'plan' && rest.length === 1) args.request = rest[0];
  else if (!(command === 'health' && rest.length === 0)) throw new Error('expected plan REQUEST.json or health');
  args.command = command;
  return args;
}

async function main(argv) {
  let args;
  try {
    args = parseArgs(argv);
  } catch (e) {
    process.stderr.write(`client.js: ${e.message}\n${USAGE}`);
    return EXIT_BAD_INPUT;
  }
  if (args.help) {
    process.stdout.write(USAGE);
    return EXIT_OK;
  }
  let connection;
  try {
    connection = connectionFrom(args.tls);
  } catch (e) {
    if (!(e instanceof InputError)) throw e;
    process.stderr.write(`client.js: ${e.message}\n`);
    return EXIT_BAD_INPUT;
  }
  try {
    if (args.command === 'plan') {
      let request;
      try {
        request = readRequest(args.request);
      } catch (e) {
        if (e instanceof InputError) {
          process.stderr.write(`client.js: ${e.message}\n`);
          return EXIT_BAD_INPUT;
        }
        process.stderr.write(`client.js: ${args.request}: ${e.message}\n`);
        return EXIT_ERROR;
      }
      const response = await plan(args.server, request, args.timeout, connection);
      process.stdout.write(JSON.stringify(response, null, 1) + '\n');
      return EXIT_OK;
    }
    const status = await checkHealth(args.server, args.service, args.timeout, connection);
    process.stdout.write(status + '\n');
    return status === 'SERVING' ? EXIT_OK : EXIT_ERROR;
  } catch (e) {
    if (e.code === undefined) throw e;
    const name = Object.keys(grpc.status).find((k) => grpc.status[k] === e.code) || e.code;
    process.stderr.write(`client.js: ${args.command} on ${args.server}: ${name}: ${e.details}\n`);
    return BAD_INPUT_CODES.has(e.code) ? EXIT_BAD_INPUT : EXIT_ERROR;
  }
}

module.exports = {
  loadPlanner, loadHealth, readRequest, plan, checkHealth, connectionFrom, LOADER_OPTIONS,
  SERVICE_CONFIG, CHANNEL_OPTIONS,
};

if (require.main === module) {
  main(process.argv.slice(2)).then((code) => {
    process.exitCode = code;
  });
}
