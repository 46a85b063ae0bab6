"""Scene saffman: the real coupled binary's Saffman lift vs Eq. 23 in a linear shear."""

import json
import subprocess
import sys

import pytest

from stirtank_orchestrator.verify import saffman

pytestmark = [pytest.mark.solver]


def test_saffman_lift_in_shear_matches_eq23(tmp_path):
    result = saffman.run(saffman.DEFAULTS)
    # hand value: 1.61 d^2 sqrt(mu rho) / sqrt(G) * (u - v) x (0, G, 0), d = 2 mm, G = 20,
    # u - v = (0.2, 0, 0.05): x = -0.05 G k, z = 0.2 G k, k = 1.61*4e-6*sqrt(1.0012)/sqrt(20)
    k = 1.61 * 4e-6 * (0.001003 * 998.2) ** 0.5 / 20**0.5
    assert result.reference["saffman_x"] == pytest.approx(-0.05 * 20 * k, rel=1e-12)
    assert result.reference["saffman_z"] == pytest.approx(0.2 * 20 * k, rel=1e-12)
    for key in ("saffman_x", "saffman_z", "curl_u_y"):
        assert abs(result.relative_error[key]) <= saffman.TARGET
    assert result.passed


def test_cli_json(tmp_path):
    out = tmp_path / "s.json"
    proc = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "verify",
                           "saffman", "--json", str(out)], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 0, proc.stderr
    record = json.loads(out.read_text())
    assert record["scene"] == "saffman" and record["passed"] is True
    assert record["measured"]["curl_u_y"] == pytest.approx(20.0, rel=1e-9)
