"""Write the scale benchmark's matrices: ROWS parachute.linear cases, one row
each, and a copy with CHANGED_PERCENT % of the cases' tf_T changed (their
inputs and outputs then differ). Plain Python: pandas is not needed here."""
import sys

rows, old_path, new_path = int(sys.argv[1]), sys.argv[2], sys.argv[3]
every = 100  # 1 % of the cases change
with open(old_path, "w") as old, open(new_path, "w") as new:
    for f in (old, new):
        f.write("case,solver,n [-],tf_T [-]\n")
    for i in range(rows):
        n = (1.0, 2.0, 3.0, 4.0, 1.5)[i % 5]
        tf_t = 0.02 + 5.0 * (i / rows)
        old.write(f"c{i},parachute.linear,{n},{tf_t!r}\n")
        if i % every == 7:
            tf_t *= 1.01
        new.write(f"c{i},parachute.linear,{n},{tf_t!r}\n")
