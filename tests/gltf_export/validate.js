// Runs the Khronos glTF-Validator on an exported file: 0 errors, and no warning whose code the
// input asset does not already have (none at all for a generated file). Prints the counts.
// Usage: node validate.js OUT.glb|.gltf [INPUT_ASSET] [--animation NAME]
//        node validate.js --case NAME EXPORTS.json   (a case written by make_exports.py)
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

function validate(file) {
  return validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 0,  // no limit
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) => (err ? reject(err) : resolve(data)));
      }),
  });
}

function codes(report, severity) {
  return new Set(report.issues.messages.filter((m) => m.severity === severity).map((m) => m.code));
}

async function main() {
  let args = process.argv.slice(2);
  if (args[0] === '--case') {
    const c = JSON.parse(fs.readFileSync(args[2], 'utf8'))[args[1]];
    if (!c) throw new Error(`no case ${args[1]} in ${args[2]}`);
    args = [path.join(path.dirname(args[2]), c.file), ...(c.asset ? [c.asset] : []), '--animation', c.animation];
  }
  const a = args.indexOf('--animation');
  const animation = a >= 0 ? args.splice(a, 2)[1] : null;
  const [out, input] = args;
  const report = await validate(out);
  const is = report.issues;
  console.log(`${path.basename(out)}: ${is.numErrors} errors, ${is.numWarnings} warnings, ${is.numInfos} infos, ${is.numHints} hints` +
              ` (validator ${report.validatorVersion}; ${report.info.animationCount} animations, ${report.info.drawCallCount} draw calls)`);
  const problems = [];
  for (const m of is.messages.filter((m) => m.severity <= 1)) console.log(`  ${m.severity ? 'warning' : 'error'} ${m.code} ${m.pointer || ''}: ${m.message}`);
  if (is.numErrors > 0) problems.push(`${is.numErrors} errors`);
  const had = input ? codes(await validate(input), 1) : new Set();
  const added = [...codes(report, 1)].filter((c) => !had.has(c));
  if (added.length) problems.push(`new warnings ${added.join(', ')}`);
  if (animation !== null) {
    const json = out.toLowerCase().endsWith('.glb') ? glbJson(fs.readFileSync(out)) : JSON.parse(fs.readFileSync(out, 'utf8'));
    const names = (json.animations || []).map((x) => x.name);
    if (!names.includes(animation)) problems.push(`no animation '${animation}' (found ${JSON.stringify(names)})`);
  }
  if (problems.length) {
    console.log(`FAIL ${out}: ${problems.join('; ')}`);
    process.exit(1);
  }
}

function glbJson(bytes) {
  const length = bytes.readUInt32LE(12);
  return JSON.parse(bytes.subarray(20, 20 + length).toString('utf8'));
}

main().catch((e) => {
  console.log(`FAIL ${e && e.stack ? e.stack : e}`);
  process.exit(1);
});
