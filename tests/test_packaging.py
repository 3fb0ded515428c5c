"""The wheel carries what the library and the service need, found from the install.

The wheel is built from this tree and installed with ``--no-deps`` into a new
virtual environment outside the repository. Its dependencies come from the
test environment's site-packages through a ``.pth`` line: appended after the
new environment's own folder, so ``pcail``, ``pcail_service`` and
``pcail_workers`` are the wheel's (asserted), and a path line does not run
that folder's own ``.pth`` files (the checkout's editable-install hook stays
out). There it trains a tiny GAIL run on the bundled dataset from the CLI,
applies the migrations, starts the service, which answers ``/health`` and
serves the dashboard.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import sysconfig
import time
import zipfile
from pathlib import Path

import httpx
import pytest

import pcail

ROOT = Path(__file__).resolve().parents[1]
WEB_STACK = ("fastapi", "starlette", "celery", "sqlalchemy", "alembic", "uvicorn")
BLOCK_WEB_STACK = f"""
import sys
class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {WEB_STACK!r}:
            raise ImportError("web stack blocked: " + name)
sys.meta_path.insert(0, Blocker())
"""


def test_the_library_imports_and_parses_its_cli_without_the_web_stack():
    code = BLOCK_WEB_STACK + (
        "import pcail.train, pcail.training, pcail.provenance\n"
        "import pcail.remote.client, pcail.bench.cli\n"
        "from pcail.cli.main import build_parser\n"
        "build_parser().parse_args(['train', '--algo', 'gail'])\n"
        f"assert not any(m.split('.')[0] in {WEB_STACK!r} for m in sys.modules)\n"
        "print('ok')\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr[-2000:]


def dockerfile_stage(name: str) -> list[list[str]]:
    """The instructions of one stage of pcail_service/Dockerfile, split into words."""
    stages: dict[str, list[list[str]]] = {}
    current: list[list[str]] = []
    for line in (ROOT / "pcail_service" / "Dockerfile").read_text().splitlines():
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "FROM":
            current = stages.setdefault(words[-1] if "AS" in words else "", [])
        current.append(words)
    return stages[name]


def _source_tree(dest: Path) -> Path:
    """What the Dockerfile's ``wheel`` stage copies, copied from this tree; its
    ``dashboard`` stage's output is ``frontend/dist``, built by the same
    ``npm ci`` and ``npm run build`` (``make frontend``)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    copies = [w[1:] for w in dockerfile_stage("wheel") if w[0] == "COPY"]
    assert ["--from=dashboard", "/src/frontend/dist", "frontend/dist"] in copies
    for *sources, target in copies:
        if sources[0] == "--from=dashboard":
            sources, target = ["frontend/dist"], "frontend/dist"
        for source in sources:
            place = dest / target / source if target.endswith("/") else dest / target
            if (ROOT / source).is_dir():
                shutil.copytree(ROOT / source, place, ignore=ignore)
            else:
                place.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy(ROOT / source, place)
    return dest


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _run(*argv: str | Path, cwd: Path, env: dict[str, str], timeout: float) -> str:
    done = subprocess.run(
        [str(a) for a in argv],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert done.returncode == 0, f"{argv}:\n{done.stdout[-2000:]}{done.stderr[-3000:]}"
    return done.stdout


@pytest.mark.slow
def test_the_wheel_installs_and_runs_outside_the_checkout(tmp_path):
    if not (ROOT / "frontend" / "dist" / "index.html").is_file():
        pytest.skip("the dashboard is not built: make frontend")
    src = _source_tree(tmp_path / "src")
    wheels = tmp_path / "wheels"
    env = {k: v for k, v in os.environ.items() if not k.startswith("PCAIL_")}
    pip = (sys.executable, "-m", "pip")
    assert ["RUN", "pip", "wheel", "--no-deps", "-w", "/wheels", "."] in (
        dockerfile_stage("wheel")
    )  # as the image builds it; without isolation, since nothing is downloaded
    build = ("wheel", "-q", "--no-deps", "--no-build-isolation", "-w", wheels, src)
    _run(*pip, *build, cwd=tmp_path, env=env, timeout=300)
    (wheel,) = wheels.glob("pcail-*.whl")
    assert wheel.name == f"pcail-{pcail.__version__}-py3-none-any.whl"
    names = set(zipfile.ZipFile(wheel).namelist())
    weights = {n for n in names if n.startswith("pcail/experts/weights/")}
    committed = {
        p.relative_to(ROOT).as_posix()
        for p in (ROOT / "pcail/experts/weights").rglob("*")
        if p.is_file()
    }
    assert weights == committed and "pcail/experts/weights/experts.json" in weights
    migrations = {
        p.name for p in (ROOT / "pcail_service/migrations/versions").glob("*.py")
    }
    assert {
        "pcail_service/migrations/env.py",
        *(f"pcail_service/migrations/versions/{m}" for m in migrations),
        "pcail_service/dashboard/index.html",
        "pcail/data/bundled/pendulum_mixture.npz",
        "pcail/data/public_datasets.json",
        "pcail_service/data/common_passwords.txt",
    } <= names
    tops = {n.split("/")[0] for n in names if "/" in n and ".dist-info" not in n}
    assert tops == {"pcail", "pcail_service", "pcail_workers"}  # nothing generic
    meta = next(n for n in names if n.endswith(".dist-info/METADATA"))
    requires = [
        line
        for line in zipfile.ZipFile(wheel).read(meta).decode().splitlines()
        if line.startswith("Requires-Dist:")
    ]
    web = [r for r in requires if any(f" {m}" in r for m in ("fastapi", "celery"))]
    assert web and all('extra == "service"' in r for r in web)

    venv = tmp_path / "venv"
    base = getattr(sys, "_base_executable", sys.executable)
    _run(base, "-m", "venv", "--without-pip", venv, cwd=tmp_path, env=env, timeout=120)
    python = venv / "bin" / "python"
    install = ("--python", python, "install", "-q", "--no-deps", "--no-index", wheel)
    _run(*pip, *install, cwd=tmp_path, env=env, timeout=300)
    purelib = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    site = Path(_run(python, "-c", purelib, cwd=tmp_path, env=env, timeout=60).strip())
    (site / "_test_dependencies.pth").write_text(
        sysconfig.get_paths()["purelib"] + "\n"
    )
    work = tmp_path / "work"
    work.mkdir()
    probe = (
        "import json, pcail, pcail_service, pcail_workers\n"
        "from pcail_service.migrate import migrations_dir\n"
        "from pcail_service.frontend import dashboard_dir\n"
        "from pcail.data.bundle import bundled_dataset_path\n"
        "from pcail.experts.policy import ExpertPolicy, weights_dir\n"
        "ExpertPolicy.load('Hopper-v5')\n"
        "print(json.dumps([pcail.__file__, pcail_service.__file__,\n"
        "    pcail_workers.__file__,\n"
        "    str(migrations_dir()), str(dashboard_dir()),\n"
        "    str(bundled_dataset_path('pendulum_mixture')),\n"
        "    str(weights_dir('Ant-v5'))]))\n"
    )
    found = json.loads(_run(python, "-c", probe, cwd=work, env=env, timeout=120))
    assert all(Path(p).is_relative_to(site) for p in found), found

    cli = venv / "bin" / "pcail"
    version = _run(cli, "--version", cwd=work, env=env, timeout=60)
    assert version.startswith(f"pcail {pcail.__version__}, torch ")  # no commit
    listed = _run(
        cli, "data", "fetch", "--list", "--dest", work, cwd=work, env=env, timeout=60
    )
    assert len(listed.splitlines()) == 40 and "raw.githubusercontent.com" in listed
    run = work / "run"
    tiny = ("--total-timesteps", "1024", "--n-steps", "128", "--eval-every", "1")
    _run(
        *(
            cli,
            "train",
            "--algo",
            "gail",
            "--env",
            "Pendulum-v1",
            "--dataset",
            found[5],
        ),
        *(*tiny, "--eval-episodes", "1", "--out", run),
        cwd=work,
        env=env,
        timeout=300,
    )
    result = json.loads((run / "result.json").read_text())
    assert result["timesteps"] == 1024 and result["versions"]["git_commit"] is None

    service_env = {
        **env,
        "PCAIL_DATA_DIR": str(work / "var"),
        "PCAIL_PORT": str(_free_port()),
        "PCAIL_ADMIN_PASSWORD": "wheel-admin-pass-1",
        "PCAIL_HEARTBEAT_S": "0.5",
        "PCAIL_BROKER_POLL_S": "0.1",
    }
    (work / "var").mkdir(mode=0o700)
    _run(
        python, "-m", "pcail_service", "migrate", cwd=work, env=service_env, timeout=120
    )
    script = (
        "from alembic.script import ScriptDirectory\n"
        "from pcail_service.migrate import alembic_config\n"
        "print(ScriptDirectory.from_config(alembic_config('')).get_current_head())"
    )
    head = _run(python, "-c", script, cwd=work, env=env, timeout=60).strip()
    with sqlite3.connect(work / "var" / "pcail.sqlite") as db:
        assert db.execute("select version_num from alembic_version").fetchall() == [
            (head,)
        ]

    server = subprocess.Popen(
        [str(python), "-m", "pcail_service", "serve"],
        cwd=work,
        env=service_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    url = f"http://127.0.0.1:{service_env['PCAIL_PORT']}"
    try:
        health: dict = {}
        deadline = time.monotonic() + 150
        while time.monotonic() < deadline and health.get("status") != "ok":
            time.sleep(1)
            try:
                health = httpx.get(f"{url}/api/v1/health", timeout=5).json()
            except httpx.HTTPError:
                continue
        assert health.get("status") == "ok", health
        assert health["database"] == "ok" and health["workers"][0]["alive"]
        index = httpx.get(f"{url}/", timeout=10)
        assert index.status_code == 200 and '<div id="root">' in index.text
        asset = index.text.split('src="', 1)[1].split('"', 1)[0]
        assert httpx.get(f"{url}{asset}", timeout=10).status_code == 200
    finally:
        server.send_signal(signal.SIGTERM)
        try:
            server.communicate(timeout=60)
        finally:
            if server.poll() is None:
                os.killpg(server.pid, signal.SIGKILL)
    deadline = time.monotonic() + 20
    while _group_alive(server.pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _group_alive(server.pid), "SIGTERM left processes of the service"


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True
