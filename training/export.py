"""Exports a trained (or the official) M-LSD network to ONNX for the C++ module.

    python3 -m training.export CKPT out.onnx [--size S]
    python3 -m training.export models/mlsd_320x320_tiny.onnx out.onnx   (an official ONNX as the source)

CKPT is a checkpoint of training.train ({"variant", "in_channels", "size", "model"}) or an official
ONNX file. The export is opset 11, NCHW input [1, C, S, S] named "image", raw output [1, 16, S/2, S/2]
named "maps": the layout cv::mlsd::createLineSegmentDetector() accepts besides the official one.
"""
import argparse
import sys

import numpy as np
import onnx
import torch
from onnx import helper, numpy_helper

from .model import MLSD
from .official import load_official_onnx


def load_any(path):
    """(model, size) from an official ONNX or a training checkpoint."""
    if path.endswith(".onnx"):
        return load_official_onnx(path)
    ckpt = torch.load(path, map_location="cpu")
    model = MLSD(ckpt["variant"], ckpt.get("in_channels", 4))
    model.load_state_dict(ckpt["model"])
    return model.eval(), int(ckpt["size"])


def _fold_constants(model):
    """Evaluates the small integer subgraphs torch 1.13 emits for F.pad at opset 11
    (ConstantOfShape, Reshape, Slice, Transpose, Cast, Concat over constants) into initializers,
    so that Pad gets constant amounts, as in the official graph."""
    g = model.graph
    const = {i.name: numpy_helper.to_array(i) for i in g.initializer}

    def attr(n, name, default=None):
        for a in n.attribute:
            if a.name == name:
                return helper.get_attribute_value(a)
        return default

    def evaluate(n, x):
        op = n.op_type
        if op == "Constant":
            return numpy_helper.to_array(attr(n, "value"))
        if op == "ConstantOfShape":
            v = attr(n, "value")
            fill = numpy_helper.to_array(v).ravel()[0] if v is not None else np.float32(0)
            return np.full(tuple(int(d) for d in x[0]), fill, dtype=np.asarray(fill).dtype)
        if op == "Reshape":
            return x[0].reshape(tuple(int(d) for d in x[1]))
        if op == "Transpose":
            return np.transpose(x[0], attr(n, "perm"))
        if op == "Cast":
            return x[0].astype(onnx.mapping.TENSOR_TYPE_TO_NP_TYPE[attr(n, "to")])
        if op == "Concat":
            return np.concatenate(x, axis=attr(n, "axis"))
        if op == "Slice":
            data, starts, ends = x[0], x[1], x[2]
            axes = x[3] if len(x) > 3 else np.arange(len(starts))
            steps = x[4] if len(x) > 4 else np.ones(len(starts), np.int64)
            sl = [slice(None)] * data.ndim
            for a, b, e, st in zip(axes, starts, ends, steps):
                sl[int(a)] = slice(int(b), None if e >= 2 ** 62 or e <= -2 ** 62 else int(e), int(st))
            return data[tuple(sl)]
        return None

    keep = []
    for n in g.node:
        value = None
        if all(i in const for i in n.input if i):
            value = evaluate(n, [const[i] for i in n.input if i])
        if value is None:
            keep.append(n)
            continue
        const[n.output[0]] = np.asarray(value)
        g.initializer.append(numpy_helper.from_array(np.asarray(value), n.output[0]))
    del g.node[:]
    g.node.extend(keep)
    live = {i for n in g.node for i in n.input}
    inits = [t for t in g.initializer if t.name in live]
    del g.initializer[:]
    g.initializer.extend(inits)
    return model


def export(model, size, out, in_channels=4):
    model.eval()
    x = torch.zeros(1, in_channels, size, size)
    torch.onnx.export(model, x, out, opset_version=11, input_names=["image"], output_names=["maps"],
                      do_constant_folding=True)
    m = _fold_constants(onnx.load(out))
    # torch's shape inference loses the sizes across Resize: state the output shape plainly.
    shape = m.graph.output[0].type.tensor_type.shape
    del shape.dim[:]
    for d in (1, 16, size // 2, size // 2):
        shape.dim.add().dim_value = d
    onnx.save(m, out)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Export M-LSD to ONNX (opset 11, NCHW, raw 16 maps)")
    ap.add_argument("ckpt")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, default=0, help="input size S (default: the checkpoint's)")
    args = ap.parse_args(argv)
    torch.set_num_threads(2)
    model, size = load_any(args.ckpt)
    size = args.size or size
    if size % 32:
        print("export: --size must be a multiple of 32", file=sys.stderr)
        return 2
    export(model, size, args.out, model.stem[0].in_channels)
    print("exported %s (%s, %dx%d) -> %s" % (args.ckpt, model.variant, size, size, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
