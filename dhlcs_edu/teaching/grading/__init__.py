"""The gradebook side of ``dhlcs check``: judging outside the student's kernel.

- :mod:`.plain`: answers as plain, typed JSON data (encoded in the kernel, decoded by
  the grader into built-in values only);
- :mod:`.inside`: what runs *inside* a sandbox (a notebook's executor, a student's
  function on test cases);
- :mod:`.sandbox`: bubblewrap, resource limits, killing the whole process tree;
- :mod:`.grader`: one submission -> one row per exercise of the instructor's list;
- :mod:`.gradebook`: CSV / table output, neutralised and escaped.

The engine never imports these modules.
"""
