// node run.js FILE.gcode: interprets FILE with cncjs' gcode-toolpath (the peer of
// bench/compare_gcode.sh) and prints one JSON line: lines, moves, seconds, lines_per_s.
'use strict';
const fs = require('fs');
const Toolpath = require('gcode-toolpath').default || require('gcode-toolpath');

const file = process.argv[2];
if (!file) {
  console.error('usage: node run.js FILE.gcode');
  process.exit(1);
}
let lines = 0;
let moves = 0;
const toolpath = new Toolpath({
  addLine: () => { moves += 1; },
  addArcCurve: () => { moves += 1; },
});
const start = process.hrtime.bigint();
toolpath.loadFromFile(file, (err) => {
  if (err) {
    console.error(err);
    process.exit(1);
  }
  const seconds = Number(process.hrtime.bigint() - start) / 1e9;
  console.log(JSON.stringify({ lines, moves, seconds, lines_per_s: lines / seconds }));
}).on('data', () => { lines += 1; });
