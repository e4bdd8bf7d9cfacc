#!/usr/bin/env python3
"""Knacke's opening-force method as a casebook user solver (protocol 1).

F_o = C_x * X_1 * q * C_DS                      (Knacke 1992, Sec. 5.5)

T. W. Knacke, "Parachute Recovery Systems Design Manual", NWC TP 6575
(Para Publishing, 1992), Sec. 5.5: the opening force is the steady drag
q*C_DS times the opening-force coefficient C_x (measured at infinite mass:
about 1.0 for a drag area that grows without overshoot, 1.3-1.8 for solid
canopies) times the force-reduction factor X_1 <= 1, which falls as the
canopy loading falls (the system slows while the canopy fills).

X_1 here is Pflanz's (E. Pflanz, "Zur Bestimmung der Verzoegerung bei
Lastenfallschirmen", ZWB FB 1626, 1942, as used by Knacke Sec. 5.5): the
drag area grows as (t/t_f)^n, gravity is neglected, and the payload mass m
decelerates under the drag alone. With the ballistic mass ratio
A = 2 m / (rho C_DS v_s t_f), m dv/dt = -q C_DS (t/t_f)^n integrates to
v_s/v = 1 + tau^(n+1) / ((n+1) A), tau = t/t_f, so E = F/(q_s C_DS) is
tau^n / (1 + tau^(n+1)/((n+1)A))^2 while filling. Its maximum is at
tau*^(n+1) = n (n+1) A / (n+2): X_1 = tau*^n ((n+2)/(2n+2))^2 when
tau* < 1, else 1/(1 + 1/((n+1) A))^2 (the end of filling). Knacke's mass
ratio R_m = rho C_DS^1.5 / m is returned beside A.
"""
import json
import math
import sys


def solve(x):
    q, cds, m, rho, t_f = x["q"], x["CdS"], x["m"], x["rho"], x["t_f"]
    n, c_x = x["n"], x["C_x"]
    v_s = math.sqrt(2.0 * q / rho)
    a = 2.0 * m / (rho * cds * v_s * t_f)
    tau = (n * (n + 1.0) * a / (n + 2.0)) ** (1.0 / (n + 1.0))
    if tau < 1.0:
        x1 = tau ** n * ((n + 2.0) / (2.0 * n + 2.0)) ** 2
    else:
        x1 = 1.0 / (1.0 + 1.0 / ((n + 1.0) * a)) ** 2
    history = []
    for k in range(501):                      # t/t_f from 0 to 10
        t = 10.0 * k / 500.0
        if t <= 1.0:
            e = t ** n / (1.0 + t ** (n + 1.0) / ((n + 1.0) * a)) ** 2
        else:
            e = 1.0 / (1.0 + 1.0 / ((n + 1.0) * a) + (t - 1.0) / a) ** 2
        history.append([t, c_x * e])
    outputs = {"F_max": c_x * x1 * q * cds, "E_max": c_x * x1, "X1": x1,
               "A": a, "R_m": rho * cds ** 1.5 / m, "V_snatch": v_s}
    return outputs, {"E_history": history}


print(json.dumps({"casebook_protocol": 1}), flush=True)
for line in sys.stdin:
    request = json.loads(line)
    try:
        outputs, series = solve(request["inputs"])
        reply = {"id": request["id"], "outputs": outputs, "series": series}
    except (ValueError, ZeroDivisionError, OverflowError) as e:
        reply = {"id": request["id"], "error": str(e)}
    print(json.dumps(reply), flush=True)
