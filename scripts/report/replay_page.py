"""The report's 3D views: report.html (the self-contained replay page of every scenario, built by
web/src/build_page.mjs) and report_3d.png (headless Chromium's picture of it), beside report.md.
Needs node and web/node_modules (scripts/setup.sh); Chromium only for the picture."""
import os
import shutil
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WEB = os.path.join(ROOT, "web")
CHROMIUM = os.environ.get("LEGWHEEL_CHROMIUM", "/usr/bin/chromium")


class ReplayPageError(RuntimeError):
    pass


def write_replay_page(out_dir, folders):
    """Writes out_dir/report.html (and report_3d.png when Chromium is there). Returns the
    markdown lines that point at them; raises ReplayPageError naming the step that failed."""
    if shutil.which("node") is None or not os.path.isdir(os.path.join(WEB, "node_modules")):
        return ["3D replay page not written: node or web/node_modules is missing "
                "(scripts/setup.sh installs them).", ""]
    html = os.path.join(out_dir, "report.html")
    runs = [f"{name}={folder}" for name, folder in folders.items()]
    res = subprocess.run(["node", os.path.join(WEB, "src", "build_page.mjs"), "--out", html, *runs],
                         capture_output=True, text=True)
    if res.returncode != 0:
        raise ReplayPageError(f"build_page failed: {res.stderr.strip() or res.stdout.strip()}")
    lines = ["## 3D replay\n",
             "[`report.html`](report.html): the robot's linkages and rims as simulated, the terrain, "
             "true (green) and estimated (orange) contact points and forces, and each leg's stance "
             "timeline with the misdetections; opens from the file system, no server needed. "
             "Each scenario folder also holds `recording.mcap` for Foxglove or rosbag2 "
             "(`scripts/export_mcap`).\n"]
    if os.path.exists(CHROMIUM):
        png = os.path.join(out_dir, "report_3d.png")
        shot = subprocess.run(["node", os.path.join(WEB, "src", "screenshot_page.mjs"), html, png],
                              capture_output=True, text=True)
        if shot.returncode != 0:
            raise ReplayPageError(f"screenshot_page failed: {shot.stderr.strip()}")
        lines.append("![3D replay, first scenario at 6.3 s](report_3d.png)\n")
    return lines
