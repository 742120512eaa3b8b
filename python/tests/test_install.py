"""`cmake --install` puts the package where /usr/bin/python3 looks (checked with a DESTDIR)."""
import os
import subprocess
import sys

import pytest


def test_install_target_puts_the_package_on_the_system_path(tmp_path):
    build = os.environ.get("ITMNAV_BUILD_DIR")
    if not build:
        pytest.skip("ITMNAV_BUILD_DIR not set (ctest sets it)")
    subprocess.run(["cmake", "--install", build], env={**os.environ, "DESTDIR": str(tmp_path)}, check=True, capture_output=True)
    inits = [os.path.join(d, f) for d, _, fs in os.walk(tmp_path) for f in fs if f == "__init__.py" and d.endswith("itmnav")]
    assert len(inits) == 1, inits
    site = os.path.dirname(os.path.dirname(inits[0]))[len(str(tmp_path)):]
    system_path = subprocess.run(["/usr/bin/python3", "-c", "import sys; print('\\n'.join(sys.path))"], capture_output=True,
                                 text=True, check=True).stdout.split()
    assert site in system_path, f"{site} is not on /usr/bin/python3's path {system_path}"
    out = subprocess.run(["/usr/bin/python3", "-c", "import itmnav; print(itmnav.__file__)"], cwd=tmp_path, capture_output=True,
                         text=True, env={"PYTHONPATH": str(tmp_path) + site, "PATH": os.environ["PATH"]}, check=True).stdout
    assert out.startswith(str(tmp_path)), out
    assert sys.executable == "/usr/bin/python3"


def test_installed_itmnav_finds_the_console_module(tmp_path):
    """`itmnav view` loads the HTTP module (libitmnav_http.so) from the install, wherever it sits."""
    build = os.environ.get("ITMNAV_BUILD_DIR")
    if not build:
        pytest.skip("ITMNAV_BUILD_DIR not set (ctest sets it)")
    subprocess.run(["cmake", "--install", build], env={**os.environ, "DESTDIR": str(tmp_path)}, check=True, capture_output=True)
    exes = [os.path.join(d, f) for d, _, fs in os.walk(tmp_path) for f in fs if f == "itmnav" and os.access(os.path.join(d, f), os.X_OK)]
    assert len(exes) == 1, exes
    served = tmp_path / "served"
    served.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "ITMNAV_HTTP_MODULE"}
    proc = subprocess.Popen([exes[0], "view", str(served), "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)
    try:
        line = proc.stdout.readline()
        assert "serving" in line and "http://" in line, (line, proc.stderr.read() if proc.poll() is not None else "")
    finally:
        proc.terminate()
        proc.wait(timeout=30)
