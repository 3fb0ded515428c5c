"""Which packages the wheel holds, and two folders it ships from outside them.

Everything else is in ``pyproject.toml``. The migrations (``alembic/``) and the
dashboard's production build (``frontend/dist``, made by ``make frontend`` or
the Dockerfile's Node stage) live outside the Python packages in the checkout;
the wheel carries them as ``backend/migrations`` and ``backend/dashboard``,
where ``backend.migrate`` and ``backend.main`` look first. A build without
``frontend/dist`` leaves the dashboard out and says so.
"""

from pathlib import Path

from setuptools import find_packages, setup

HERE = Path(__file__).resolve().parent
packages = find_packages(include=["pcail*", "backend*", "workers*"])
package_dir = {"backend.migrations": "alembic"}  # their files: pyproject.toml
packages.append("backend.migrations")
if (HERE / "frontend" / "dist" / "index.html").is_file():
    packages.append("backend.dashboard")
    package_dir["backend.dashboard"] = "frontend/dist"
else:
    print("warning: frontend/dist is not built; the wheel has no dashboard")

setup(packages=packages, package_dir=package_dir)
