"""OpenFOAM plumbing: dictionaries and fields (:mod:`.foam`), running utilities and parsing logs
(:mod:`.foam_run`), the parallel cached case runner with its convergence judgement
(:mod:`.runner`)."""
