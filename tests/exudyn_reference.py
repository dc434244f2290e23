"""Independent reference for large-displacement ANCF frame dynamics: Exudyn's ANCFCable2D.

Plain data in, numbers out; nothing here imports seisframe. The element is Gerstmayr's planar
ANCF cable (Exudyn ``ObjectANCFCable2D`` on ``NodePoint2DSlope1`` nodes): the same nodal
coordinates as the paper's element (position and slope dr/dx at both ends) and the same cubic
Hermite shape functions, hence the same consistent mass matrix. Its elastic forces differ from
the paper's (Exudyn's documentation of ObjectANCFCable2D):

- axial strain ``eps = |r'| - 1`` integrated along the element (Gauss order 9), against the paper's
  chord strain ``(l_d - l)/l`` (eq. 8);
- bending strain: the material curvature ``K = e3 . (r' x r'') / |r'|^2`` (Gauss order 5), against
  the paper's ``|r''|`` (eq. 12). Exudyn offers no ``|r''|`` option (a bending-moment user function
  can change M(K) but not the strain measure), so the exact curvature is used.

For a nearly inextensible beam (|r'| = 1 + O(eps)) both measures agree to O(eps); what is left is
the different handling of the slope length, which the paper's element leaves to the bending term.

Frames: each member is a straight line of ``elements`` cables with its own nodes. At a frame
node shared by several members, every member gets its own Exudyn node and the members after the
first are tied to the first by four linear constraints (``ObjectConnectorCoordinateVector`` on
``MarkerNodeCoordinates``, which include the reference values): equal position, and
``slope_k = R(theta_k - theta_1) slope_1`` with theta the member's reference direction (a rigid
corner, the paper's eq. 31). A pinned support fixes the node's x and y (``ObjectConnectorCoordinate``
to a ``NodePointGround``), the slope is free. Gravity (``LoadMassProportional``) acts along -y.
Start: at rest in the undeformed (reference) configuration. Integration: Exudyn's implicit
index-3 solver, either Newmark (beta = 1/4, gamma = 1/2, the trapezoidal rule) or
generalized-alpha with a given spectral radius.
"""

import math

import numpy as np


def simulate(nodes, members, section, pinned, record, dt, duration, gravity=9.81,
             integrator="newmark", spectral_radius=1.0, tolerance=1e-8, verbose=0):
    """Simulate a planar ANCF cable frame released from rest under gravity.

    Parameters
    ----------
    nodes : dict name -> (x, y) [m]
    members : list of dicts {"from", "to", "elements"}
    section : dict {"E", "A", "I", "rho"} (SI), the same for every member
    pinned : iterable of node names whose position is fixed (slope free)
    record : iterable of node names whose position is returned: frame nodes, or "from-to:k" for the
        k-th interior node of member from-to (k = 1 .. elements-1)
    dt, duration : time step and end time [s]
    integrator : "newmark" (trapezoidal rule) or "generalized-alpha" (with spectral_radius; at 1.0
        Exudyn's generalized-alpha gave results identical to its Newmark here)
    tolerance : Newton relative tolerance (the absolute one sits just above round-off, 1e-13 EA)
    verbose : Exudyn's timeIntegration.verboseMode

    Returns
    -------
    dict: "time" (n+1,), "position" {name: (n+1, 2) absolute x, y}
    """
    import exudyn as exu
    from exudyn.itemInterface import (LoadMassProportional, MarkerBodyMass, MarkerNodeCoordinate,
                                      MarkerNodeCoordinates, NodePoint2DSlope1, NodePointGround,
                                      ObjectANCFCable2D, ObjectConnectorCoordinate,
                                      ObjectConnectorCoordinateVector, SensorNode)

    E, A, I, rho = (float(section[k]) for k in ("E", "A", "I", "rho"))
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))

    # frame node -> list of (exudyn node, member direction angle) in member order
    ends = {name: [] for name in nodes}
    interior = {}   # "from-to:k" -> exudyn node of the k-th interior node of a member
    for member in members:
        a = np.asarray(nodes[member["from"]], float)
        b = np.asarray(nodes[member["to"]], float)
        n = int(member["elements"])
        length = float(np.linalg.norm(b - a))
        t = (b - a) / length
        theta = math.atan2(t[1], t[0])
        chain = []
        for k in range(n + 1):
            p = a + (b - a) * k / n
            chain.append(mbs.AddNode(NodePoint2DSlope1(
                referenceCoordinates=[p[0], p[1], t[0], t[1]])))
        for k in range(n):
            cable = mbs.AddObject(ObjectANCFCable2D(
                length=length / n, massPerLength=rho * A,
                bendingStiffness=E * I, axialStiffness=E * A, useReducedOrderIntegration=0,
                nodeNumbers=[chain[k], chain[k + 1]]))
            marker = mbs.AddMarker(MarkerBodyMass(bodyNumber=cable))
            mbs.AddLoad(LoadMassProportional(markerNumber=marker, loadVector=[0.0, -gravity, 0.0]))
        for k in range(1, n):
            interior[f'{member["from"]}-{member["to"]}:{k}'] = chain[k]
        ends[member["from"]].append((chain[0], theta))
        ends[member["to"]].append((chain[-1], theta))

    for name, joined in ends.items():
        if not joined:
            continue
        first, theta1 = joined[0]
        m_first = mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=first))
        for other, theta in joined[1:]:      # rigid joint: c = X1 q_other - X0 q_first = 0
            c, s = math.cos(theta - theta1), math.sin(theta - theta1)
            x0 = np.eye(4)
            x0[2:, 2:] = [[c, -s], [s, c]]
            m_other = mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=other))
            mbs.AddObject(ObjectConnectorCoordinateVector(
                markerNumbers=[m_first, m_other], scalingMarker0=x0, scalingMarker1=np.eye(4),
                offset=np.zeros(4)))
        if name in pinned:
            for coordinate in (0, 1):
                m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=first, coordinate=coordinate))
                mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[ground_marker, m]))

    record = list(record)
    sensors = {}
    for name in record:
        node = interior[name] if name in interior else ends[name][0][0]
        sensors[name] = mbs.AddSensor(SensorNode(
            nodeNumber=node, storeInternal=True, writeToFile=False,
            outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()

    n_steps = int(round(duration / dt))
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = n_steps
    settings.timeIntegration.endTime = n_steps * dt
    settings.timeIntegration.verboseMode = verbose
    settings.timeIntegration.adaptiveStep = False
    settings.timeIntegration.newton.useModifiedNewton = False
    settings.timeIntegration.newton.relativeTolerance = tolerance
    # residual round-off floor is about EA * 1e-15 (axial forces of O(EA) cancel): stop just above it
    settings.timeIntegration.newton.absoluteTolerance = 1e-13 * E * A
    settings.timeIntegration.newton.maxIterations = 50
    alpha = settings.timeIntegration.generalizedAlpha
    if integrator == "newmark":
        alpha.useNewmark = True
        alpha.newmarkBeta = 0.25
        alpha.newmarkGamma = 0.5
    elif integrator == "generalized-alpha":
        alpha.useNewmark = False
        alpha.spectralRadius = float(spectral_radius)
    else:
        raise ValueError(f"unknown integrator {integrator!r}")
    alpha.useIndex2Constraints = False
    alpha.computeInitialAccelerations = True
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = dt
    settings.show.computationTime = False
    settings.show.statistics = False
    ok = mbs.SolveDynamic(settings, showHints=True)
    if ok is False:
        raise RuntimeError("Exudyn dynamic solver did not converge")

    time = None
    position = {}
    for name in record:
        data = np.asarray(mbs.GetSensorStoredData(sensors[name]))
        if len(data) != n_steps + 1:
            raise RuntimeError(f"Exudyn sensor stored {len(data)} samples, expected {n_steps + 1}")
        time = data[:, 0]
        position[name] = data[:, 1:3].copy()
    return {"time": time, "position": position}
