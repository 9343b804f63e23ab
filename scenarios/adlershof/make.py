#!/usr/bin/env python3
"""make.py - writes the Adlershof bus scenario of busca's scenarios/adlershof.

The network is SUMO's own: $SUMO_HOME/tools/game/DRT/osm.net.xml, an
OpenStreetMap extract of Berlin-Adlershof (Rudower Chaussee, Ernst-Ruska-Ufer,
Groß-Berliner Damm) shipped with SUMO 1.15. The bus lines, stops and car
demand here are busca's, not BVG's: two lines that share the eastern end of
Rudower Chaussee, a stop every ~250 m on the kerb-side lane buses may use,
and car flows between the network's main entries, routed by SUMO.

    SUMO_HOME=/usr/share/sumo python3 make.py      # rewrites the three files

Deterministic (no randomness): rerunning gives the same files.
"""
import os
import sys

SUMO_HOME = os.environ.get("SUMO_HOME", "/usr/share/sumo")
sys.path.append(os.path.join(SUMO_HOME, "tools"))
import sumolib  # noqa: E402

NET = os.path.join(SUMO_HOME, "tools", "game", "DRT", "osm.net.xml")
HERE = os.path.dirname(os.path.abspath(__file__))
SPACING = 250.0     # m between stops along a line
STOP_LENGTH = 20.0  # m, one bus plus margin

net = sumolib.net.readNet(NET)


def path(a, b, via=()):
    pts = [a, *via, b]
    edges = []
    for x, y in zip(pts, pts[1:]):
        p, _ = net.getShortestPath(net.getEdge(x), net.getEdge(y), vClass="bus")
        assert p, (x, y)
        edges += [e.getID() for e in (p if not edges else p[1:])]
    return edges


# Line 1: Ernst-Ruska-Ufer westward, through the science park, then east
# along Rudower Chaussee; line 2: Groß-Berliner Damm south, then the same
# eastern end of Rudower Chaussee.
LINES = {
    "1": path("48858193#0", "52036180#4", via=["143308542#0"]),
    "2": path("70130339#0", "52036180#4", via=["143308552#1"]),
}


def kerb_lane(edge):
    """The rightmost lane of an edge that buses may use."""
    return next(l for l in edge.getLanes() if l.allows("bus"))


def stops_for(route, taken):
    """A stop about every SPACING m on edges long enough for one."""
    out, run = [], SPACING / 2
    for eid in route:
        e = net.getEdge(eid)
        run += e.getLength()
        if run >= SPACING and e.getLength() >= STOP_LENGTH + 10 and eid not in taken:
            out.append(eid)
            taken.add(eid)
            run = 0.0
        elif eid in taken:
            run = 0.0
    return out


def street(edge):
    name = edge.getName() or "unnamed"
    return "".join(c for c in name.replace("ß", "ss") if c.isalnum())


def main():
    taken, stops = set(), []
    for line, route in LINES.items():
        for eid in stops_for(route, taken):
            stops.append((eid, line))
    # ids in order along line 1, then line 2: natural order is line order
    with open(os.path.join(HERE, "stops.add.xml"), "w", encoding="utf-8") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                "<!-- written by make.py: bus stops of busca's Adlershof scenario -->\n"
                "<additional>\n")
        for k, (eid, line) in enumerate(stops, 1):
            e = net.getEdge(eid)
            lane = kerb_lane(e)
            end = lane.getLength() - 5.0
            served = [l for l, r in LINES.items() if eid in r]
            f.write('  <busStop id="s%02d_%s" lane="%s" startPos="%.2f" endPos="%.2f" '
                    'name="%s" lines="%s"/>\n'
                    % (k, street(e), lane.getID(), end - STOP_LENGTH, end, e.getName(),
                       " ".join(served)))
        f.write("</additional>\n")
    with open(os.path.join(HERE, "lines.rou.xml"), "w", encoding="utf-8") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                "<!-- written by make.py: two bus lines and the car demand -->\n"
                "<routes>\n"
                '  <vType id="bus" vClass="bus" length="12" minGap="2.5" accel="1.2" '
                'decel="4" maxSpeed="13.89" color="red"/>\n'
                '  <vType id="car" vClass="passenger" color="yellow"/>\n')
        for line, route in LINES.items():
            f.write('  <route id="line%s" edges="%s"/>\n' % (line, " ".join(route)))
        # line 1 every 4 min, line 2 every 8 min, for 2.5 h
        f.write('  <flow id="bus1" type="bus" route="line1" line="1" begin="0" end="9000" '
                'period="240" departSpeed="max" departLane="best"/>\n'
                '  <flow id="bus2" type="bus" route="line2" line="2" begin="120" end="9000" '
                'period="480" departSpeed="max" departLane="best"/>\n')
        # cars between the main entries (SUMO routes them at departure)
        pairs = [("46039050#0", "52036180#4", 300), ("206889086#1", "143308532#0", 300),
                 ("70130339#0", "52036180#4", 200), ("48858193#0", "190083610", 150),
                 ("190083610", "142575667#0", 150), ("46039050#0", "31050360#0", 100)]
        for k, (a, b, per_hour) in enumerate(pairs):
            p, _ = net.getShortestPath(net.getEdge(a), net.getEdge(b), vClass="passenger")
            assert p, (a, b)
            f.write('  <flow id="cars%d" type="car" from="%s" to="%s" begin="0" end="9000" '
                    'vehsPerHour="%d" departSpeed="max" departLane="best"/>\n'
                    % (k, a, b, per_hour))
        f.write("</routes>\n")
    print("%d stops; line 1 %d edges, line 2 %d edges" % (len(stops), len(LINES["1"]),
                                                         len(LINES["2"])))


if __name__ == "__main__":
    main()
