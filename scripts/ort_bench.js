// ONNX Runtime (onnxruntime-node) timing of an unmodified M-LSD ONNX on a prepared input blob.
//   node scripts/ort_bench.js MODEL.onnx INPUT.bin THREADS RUNS
// INPUT.bin: float32 NHWC [1,S,S,4] as mlsd_speed writes it. Prints "ort_ms <median>" after 3
// warm-ups (the network only: the graph's own sigmoid and max-pool included).
const ort = require('onnxruntime-node');
const fs = require('fs');

async function main() {
  const [model, input, threads, runs] = process.argv.slice(2);
  if (!model || !input) { console.error('usage: ort_bench.js MODEL INPUT THREADS RUNS'); process.exit(2); }
  const session = await ort.InferenceSession.create(model, {
    intraOpNumThreads: Number(threads || 1), interOpNumThreads: 1, executionProviders: ['cpu'],
    graphOptimizationLevel: 'all'});
  const name = session.inputNames[0];
  const buf = fs.readFileSync(input);
  const data = new Float32Array(buf.buffer, buf.byteOffset, buf.length / 4);
  const s = Math.round(Math.sqrt(data.length / 4));
  const feeds = {[name]: new ort.Tensor('float32', data, [1, s, s, 4])};
  for (let i = 0; i < 3; i++) await session.run(feeds);
  const ms = [];
  for (let i = 0; i < Number(runs || 15); i++) {
    const t0 = process.hrtime.bigint();
    await session.run(feeds);
    ms.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  ms.sort((a, b) => a - b);
  console.log('ort_ms ' + ms[Math.floor(ms.length / 2)].toFixed(3));
}
main().catch((e) => { console.error('ort_bench: ' + e.message); process.exit(1); });
