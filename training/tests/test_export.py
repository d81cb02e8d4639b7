"""Export: opset 11, NCHW [1,4,S,S] -> [1,16,S/2,S/2], nothing the C++ loader must fold."""
import os

import onnx
import pytest

from training.export import main as export_main


def test_export_of_official_weights_has_the_pytorch_layout(models_dir, tmp_path):
    out = str(tmp_path / "tiny.onnx")
    assert export_main([os.path.join(models_dir, "mlsd_320x320_tiny.onnx"), out]) == 0
    m = onnx.load(out)
    assert m.opset_import[0].version == 11
    dims = lambda v: [d.dim_value for d in v.type.tensor_type.shape.dim]
    assert dims(m.graph.input[0]) == [1, 4, 320, 320]
    assert dims(m.graph.output[0]) == [1, 16, 160, 160]
    ops = {n.op_type for n in m.graph.node}
    assert ops <= {"Conv", "Clip", "Relu", "Add", "Pad", "Resize", "Concat", "Mul", "Sub"}, ops
