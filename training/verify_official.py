"""Shows that training.model.MLSD with the official weights computes the official ONNX model.

    python3 -m training.verify_official --onnx models/mlsd_512x512_large.onnx --image IMG

Runs the PyTorch network (weights from official.load_official_onnx) and the unmodified official
graph (through OpenCV's dnn, after the same three in-memory rewrites the C++ loader makes so that
OpenCV 4.6 imports it) on the image, pre-processed as the official pipeline. Prints the maximum
absolute difference over the 16 output maps and whether the segments decoded from both (official
decode) are the same, as its last line:
    max_abs_diff: <v> lines_identical: <true|false>
"""
import argparse
import sys

import cv2
import numpy as np
import onnx
import torch
from onnx import helper, numpy_helper

from .decode import decode_official, preprocess
from .official import load_official_onnx


def _opencv_importable(model):
    """The official graph with the constructs OpenCV 4.6 cannot import rewritten (see the C++
    module's graph/importer_rewrites.cpp) and the 16-map tensor added as an output."""
    g = model.graph
    consts = {i.name: numpy_helper.to_array(i) for i in g.initializer}
    keep = []
    for n in g.node:
        if n.op_type == "Split" and n.input[0] in consts:  # constant Pad amounts
            a = consts[n.input[0]]
            parts = [helper.get_attribute_value(x) for x in n.attribute if x.name == "split"][0]
            off = 0
            for o, k in zip(n.output, parts):
                consts[o] = a[off:off + k]
                off += k
            continue
        if n.op_type == "Concat" and all(i in consts for i in n.input):
            consts[n.output[0]] = np.concatenate([consts[i] for i in n.input])
            g.initializer.append(numpy_helper.from_array(consts[n.output[0]], n.output[0]))
            continue
        keep.append(n)
    del g.node[:]
    g.node.extend(keep)
    maps = None
    for n in g.node:
        if n.op_type == "Clip" and len(n.input) == 3:
            lo, hi = float(consts[n.input[1]]), float(consts[n.input[2]])
            del n.input[1:]
            n.attribute.extend([helper.make_attribute("min", lo), helper.make_attribute("max", hi)])
        if n.op_type == "Slice" and len(n.input) >= 4 and n.input[3] in consts:
            starts, ends, axes = consts[n.input[1]], consts[n.input[2]], consts[n.input[3]]
            kept = sorted((a, s, e) for a, s, e in zip(axes, starts, ends) if not (s == 0 and e >= 2 ** 31 - 1))
            for j, arr in enumerate(([k[1] for k in kept], [k[2] for k in kept], [k[0] for k in kept])):
                name = "%s_mlsd%d" % (n.name, j)
                g.initializer.append(numpy_helper.from_array(np.array(arr, dtype=np.int64), name))
                n.input[j + 1] = name
            maps = n.input[0]
    s = [d.dim_value for d in g.input[0].type.tensor_type.shape.dim][1]
    g.output.append(helper.make_tensor_value_info(maps, onnx.TensorProto.FLOAT, [1, 16, s // 2, s // 2]))
    return model, maps


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--onnx", required=True)
    ap.add_argument("--image", required=True)
    args = ap.parse_args(argv)
    torch.set_num_threads(2)
    image = cv2.imread(args.image, cv2.IMREAD_COLOR)
    if image is None:
        print("verify_official: cannot read image '%s'" % args.image, file=sys.stderr)
        return 1
    net_pt, size = load_official_onnx(args.onnx)
    x = preprocess(image, size)  # [1, 4, S, S]
    with torch.no_grad():
        maps_pt = net_pt(torch.from_numpy(x)).numpy()

    model, maps_name = _opencv_importable(onnx.load(args.onnx))
    net_cv = cv2.dnn.readNetFromONNX(model.SerializeToString())
    net_cv.setInput(np.ascontiguousarray(x.transpose(0, 2, 3, 1)))  # the official NHWC input
    maps_cv = net_cv.forward(maps_name)

    diff = float(np.abs(maps_pt - maps_cv).max())
    h, w = image.shape[:2]
    lines_pt, _ = decode_official(maps_pt, size, (w, h))
    lines_cv, _ = decode_official(maps_cv, size, (w, h))
    same = len(lines_pt) == len(lines_cv) and (len(lines_pt) == 0 or float(np.abs(lines_pt - lines_cv).max()) < 0.01)
    print("maps: %s, segments: PyTorch %d, official ONNX %d" % (maps_pt.shape, len(lines_pt), len(lines_cv)))
    print("max_abs_diff: %.3g lines_identical: %s" % (diff, "true" if same else "false"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
