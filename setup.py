"""Which packages the wheel holds, and the one folder it ships from outside them.

Everything else is in ``pyproject.toml``. The migrations
(``pcail_service/migrations``: Alembic's folder, no ``__init__.py``) are added
by name. The dashboard's production build (``frontend/dist``, made by ``make
frontend`` or the Dockerfile's Node stage) lives outside the Python packages in
the checkout; the wheel carries it as ``pcail_service/dashboard``, where
``pcail_service.frontend`` looks first. A build without ``frontend/dist`` leaves
the dashboard out and says so.
"""

from pathlib import Path

from setuptools import find_packages, setup

HERE = Path(__file__).resolve().parent
packages = find_packages(include=["pcail*", "pcail_service*", "pcail_workers*"])
packages.append("pcail_service.migrations")  # its files: pyproject.toml
package_dir = {}
if (HERE / "frontend" / "dist" / "index.html").is_file():
    packages.append("pcail_service.dashboard")
    package_dir["pcail_service.dashboard"] = "frontend/dist"
else:
    print("warning: frontend/dist is not built; the wheel has no dashboard")

setup(packages=packages, package_dir=package_dir)
