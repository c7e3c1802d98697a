"""`skillcomposer ui`: serve the web page (binds 127.0.0.1 unless told otherwise)."""

from __future__ import annotations

import argparse
import errno
import os
import socket
import sys
from collections.abc import Callable

from ..config import SCENES, VARIANTS, Config, add_llm_arguments, config_from_args, scene_arg
from ..core.errors import UsageError
from ..sim.render import select_gl_backend

AUTH_ENV = "SKILLCOMPOSER_UI_AUTH"
LOOPBACK = ("127.0.0.1", "localhost", "::1")

# `ui --study FILE` serves the study page, which the study room builds on this one. ui may not import study, so the
# root CLI hands in the study room's loader: (study file, config, records folder) -> a function that serves the
# checked study with the server options; a bad file raises UsageError before anything starts.
StudyLoader = Callable[[str, Config, str], Callable[..., None]]


def register(subparsers, study_loader: StudyLoader | None = None) -> None:
    p = subparsers.add_parser("ui", help="open the web page: chat beside a live camera of the robot",
                              description="Serve the SkillComposer page. Each browser tab gets its own world; "
                              "all tabs share the skill library (--db).")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=int, default=7860, help="port (default 7860)")
    p.add_argument("--auth", default=None, metavar="USER:PASS",
                   help=f"ask for this user name and password before serving the page (default: ${AUTH_ENV}); "
                   "use it whenever --host exposes the page to the network")
    p.add_argument("--scene", type=scene_arg, default=None, metavar="{" + ",".join(SCENES) + "} or FILE.yaml",
                   help="scene a new tab starts in (default objects), or a scene file of your own")
    p.add_argument("--variant", choices=tuple(VARIANTS), default=None, help="ablation system (default full)")
    p.add_argument("--db", default=None, help="skill library SQLite file (default: in memory, lost on exit)")
    p.add_argument("--seed", type=int, default=None, help="scene seed (default 0)")
    p.add_argument("--max-sessions", dest="max_sessions", type=int, default=8,
                   help="most browser tabs served at once, each with its own world (default 8)")
    p.add_argument("--speed", type=float, default=1.0, help="playback speed of the arm in the camera "
                   "(1 = real time)")
    p.add_argument("--camera-detail", dest="camera_detail", choices=("auto", "full", "reduced", "coarse",
                   "fast"), default="auto", help="robot meshes in the camera: full, reduced (the same meshes with "
                   "about half the triangles, ~1.4x cheaper), coarse (a fifth of them, ~2x cheaper), fast "
                   "(collision shapes, ~2.7x cheaper), or auto (full until it cannot keep up, then a step down at a "
                   "time; default)")
    p.add_argument("--camera-fps", dest="camera_fps", type=float, default=None,
                   help="most frames per second the camera renders (default: ui/app.py CAMERA_FPS, 40)")
    p.add_argument("--study", default=None, metavar="STUDY.yaml",
                   help="serve the user-study page for this study file instead of the main page")
    p.add_argument("--study-out", dest="study_out", default="study-data", metavar="DIR",
                   help="folder for the study's records (study.db; default ./study-data)")
    add_llm_arguments(p)
    p.set_defaults(func=cmd_ui, study_loader=study_loader)


def cmd_ui(args: argparse.Namespace) -> int:
    if not 0 < args.port < 65536:
        raise UsageError(f"--port {args.port} is not a TCP port (1-65535)")
    if args.max_sessions < 1:
        raise UsageError("--max-sessions must be at least 1")
    if not args.speed > 0:
        raise UsageError("--speed must be positive (1 = real time)")
    if args.camera_fps is not None and not 1 <= args.camera_fps <= 60:
        raise UsageError("--camera-fps must be between 1 and 60")
    auth = parse_auth(args.auth if args.auth is not None else os.environ.get(AUTH_ENV))
    config = config_from_args(args)
    check_port_free(args.host, args.port)
    select_gl_backend()  # before anything imports mujoco (a study's checks do): EGL if it works here, else OSMesa
    serve_study = _load_study(args, config) if args.study else None
    from .app import CAMERA_FPS, streamer_factory
    from .page import launch  # gradio is slow to import; only the ui command pays for it

    camera = streamer_factory(args.camera_detail, args.camera_fps or CAMERA_FPS)
    where = "this machine only" if args.host in LOOPBACK else "the network"
    print(f"SkillComposer on http://{args.host}:{args.port} ({where}"
          f"{', sign-in required' if auth else ''}); "
          f"{'offline planner (no LLM configured)' if config.llm.backend == 'offline' else config.llm.label}")
    if args.host not in LOOPBACK and auth is None:
        print(f"warning: anyone who can reach {args.host}:{args.port} can drive the robot and edit the skills; "
              f"pass --auth USER:PASS or set {AUTH_ENV}", file=sys.stderr)
    if serve_study is not None:
        serve_study(host=args.host, port=args.port, max_sessions=args.max_sessions, speed=args.speed,
                    make_streamer=camera, auth=auth)
        return 0
    launch(config, host=args.host, port=args.port, max_sessions=args.max_sessions, speed=args.speed,
           make_streamer=camera, auth=auth)
    return 0


def check_port_free(host: str, port: int) -> None:
    """A port another server listens on is a usage error before the page is built (Gradio's own message names
    its environment variable and launch() parameter, and came after "SkillComposer on http://...")."""
    try:
        family, kind, proto, _, addr = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
    except socket.gaierror as e:
        raise UsageError(f"--host {host}: not an address of this machine ({e.strerror})") from None
    with socket.socket(family, kind, proto) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as uvicorn does: a closing socket is no obstacle
        try:
            s.bind(addr)
        except OSError as e:
            if e.errno == errno.EADDRINUSE:
                raise UsageError(f"port {port} on {host} is in use (another `skillcomposer ui`?): pass --port "
                                 "with a free one, e.g. --port " + str(port + 1 if port < 65535 else 7860)) from None
            raise UsageError(f"cannot serve on {host}:{port} ({e.strerror}): pass another --host or --port") from None


def _load_study(args: argparse.Namespace, config: Config) -> Callable[..., None]:
    """The study file, checked before the server starts (a bad file is a usage error, exit 2)."""
    if args.study_loader is None:
        raise UsageError("--study is served by `skillcomposer ui`, which registers the study page")
    return args.study_loader(args.study, config, args.study_out)


def parse_auth(text: str | None) -> tuple[str, str] | None:
    """"user:pass" -> (user, pass); None or "" -> None (no sign-in). The password may contain ':'."""

    if not text:
        return None
    user, sep, password = text.partition(":")
    if not sep or not user.strip() or not password:
        raise UsageError(f"--auth / {AUTH_ENV} must be USER:PASS with both parts non-empty")
    return user.strip(), password
