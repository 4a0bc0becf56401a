// Validate glTF files with the Khronos glTF-Validator (npm package gltf-validator):
// node validate_gltf.js FILE... prints one JSON report per line ({uri, issues: {numErrors, ...}, messages}).
const fs = require("fs");
const path = require("path");
const validator = require("gltf-validator");

async function validate(file) {
  const data = new Uint8Array(fs.readFileSync(file));
  const dir = path.dirname(file);
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    maxIssues: 50,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.join(dir, decodeURIComponent(uri)), (err, buf) => (err ? reject(err.toString()) : resolve(new Uint8Array(buf))));
      }),
  });
  const issues = report.issues;
  return { uri: file, numErrors: issues.numErrors, numWarnings: issues.numWarnings, numInfos: issues.numInfos,
           messages: issues.messages.filter((m) => m.severity <= 1) };
}

(async () => {
  for (const file of process.argv.slice(2)) console.log(JSON.stringify(await validate(file)));
})().catch((e) => { console.error(String(e)); process.exit(2); });
