"""cmake --install into a temporary prefix, then `import vispnmpc` from a folder outside the source tree with only
PYTHONPATH pointing into the prefix."""
import os
import subprocess
import sys
import sysconfig


def test_installed_module_imports(build_dir, tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(build_dir), "--prefix", str(prefix)], check=True,
                   stdout=subprocess.DEVNULL)
    site = prefix / ("lib/python%d.%d/dist-packages" % sys.version_info[:2])
    assert list(site.glob("vispnmpc*" + sysconfig.get_config_var("EXT_SUFFIX")))
    env = {k: val for k, val in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["PYTHONPATH"] = str(site)
    work = tmp_path / "elsewhere"
    work.mkdir()
    code = ("import vispnmpc, numpy; t = vispnmpc.ServoNMPC(); "
            "s = vispnmpc.FeatureSphereSO3.from_bearing([0, 0, 1], 4.0); "
            "print(vispnmpc.__file__); print(t.compute_control_law(s, [0, 0, 0], [0, 0, 0, 1]).shape)")
    out = subprocess.run([sys.executable, "-c", code], cwd=work, env=env, check=True, capture_output=True, text=True)
    lines = out.stdout.splitlines()
    assert lines[0].startswith(str(prefix)) and lines[1] == "(4,)"
