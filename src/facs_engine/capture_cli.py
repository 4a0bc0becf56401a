"""The ``send`` command (registered through the same ``register_commands`` hook plugins use)."""

from __future__ import annotations

import sys

from .hookspecs import hookimpl


def _send(args) -> int:
    from .keyvalue import parse_settings
    from .library import load_library
    from .capture import read_table, table_frames
    from .capture.send import messages, send

    library = load_library()
    capture = {**parse_settings(args.capture), **({"format": args.table_format} if args.table_format else {})}
    frames = table_frames(read_table(args.table, capture, library), args.fps, capture, library)
    for w in frames.warnings:
        print(f"facs-engine: warning: {w}", file=sys.stderr)
    payloads = messages(frames, args.format, args.speed)
    for _ in range(args.loop or 1):
        n = send(payloads, args.url, frames.fps, realtime=args.realtime)
    print(f"sent {n} message(s) at {frames.fps:g} fps to {args.url}")
    return 0


@hookimpl
def register_commands(subparsers):
    p = subparsers.add_parser("send", help="replay a capture table as live AU messages (UDP/TCP), for demos and tests")
    p.add_argument("table", help="OpenFace, Py-Feat, ARKit or generic table (.csv, .jsonl)")
    p.add_argument("url", help="udp://127.0.0.1:5000 or tcp://127.0.0.1:5000")
    p.add_argument("--fps", type=float, help="message rate (default: the table's own)")
    p.add_argument("--realtime", action="store_true", help="pace the messages at the frame rate (else as fast as possible)")
    p.add_argument("--format", choices=["generic", "openfacs"], default="generic", help="message form (default generic: keeps L/R sides)")
    p.add_argument("--speed", type=float, help="openFACS Speed to send with every message")
    p.add_argument("--loop", type=int, default=1, metavar="N", help="send the table N times")
    p.add_argument("--table-format", choices=["openface", "pyfeat", "arkit", "generic"])
    p.add_argument("--capture", action="append", default=[], metavar="KEY=VALUE", help="capture table option")
    p.set_defaults(run=_send)
