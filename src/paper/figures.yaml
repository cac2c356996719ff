# The published figures of the R-FAC paper: Guo, Kang, Yau, Chew and Rus,
# "R-FAC: Resilient Value Function Factorization for Multirobot Efficient
# Search With Individual Failure Probabilities", IEEE Transactions on
# Robotics, Tables II-V, transcribed for comparison (`rmures compare`).
# RS is the resiliency score E[T] / t_max (smaller is better; the paper
# prints "x100%" but tabulates fractions). The paper's protocol (Sec. V-C):
# robots at the depot (MUSEUM node 1, OFFICE node 43), target uniform over
# nodes that are neither the depot nor adjacent to it, random walk,
# t_max = 2n, 1000 evaluation runs per cell. Table III's OFFICE rows are
# garbled in the paper's extracted text; these are the cleaned reading.
# Algorithm names follow rmures's (`ce_pg` is CE-PG, `msac_searcher` is
# mSAC-Searcher, ...).

# Table II: RS under pre-deployment failures (each robot out with probability rho).
predeployment:
  - {graph: museum, robots: 3, rho: 0.1, rs: {v2dn: 0.169, vdn: 0.24, ce_pg: 0.241, pd_fac: 0.268, drl_searcher: 0.237, milp: 0.473, fhpe: 0.352, msac_searcher: 0.282}}
  - {graph: museum, robots: 3, rho: 0.2, rs: {v2dn: 0.19, vdn: 0.218, ce_pg: 0.402, pd_fac: 0.309, drl_searcher: 0.318, milp: 0.521, fhpe: 0.484, msac_searcher: 0.394}}
  - {graph: museum, robots: 3, rho: 0.3, rs: {v2dn: 0.216, vdn: 0.328, ce_pg: 0.495, pd_fac: 0.499, drl_searcher: 0.406, milp: 0.565, fhpe: 0.538, msac_searcher: 0.527}}
  - {graph: museum, robots: 4, rho: 0.1, rs: {v2dn: 0.147, vdn: 0.206, ce_pg: 0.201, pd_fac: 0.19, drl_searcher: 0.176, milp: 0.397, fhpe: 0.282, msac_searcher: 0.221}}
  - {graph: museum, robots: 4, rho: 0.2, rs: {v2dn: 0.173, vdn: 0.265, ce_pg: 0.343, pd_fac: 0.229, drl_searcher: 0.253, milp: 0.494, fhpe: 0.431, msac_searcher: 0.306}}
  - {graph: museum, robots: 4, rho: 0.3, rs: {v2dn: 0.227, vdn: 0.313, ce_pg: 0.39, pd_fac: 0.374, drl_searcher: 0.314, milp: 0.523, fhpe: 0.487, msac_searcher: 0.39}}
  - {graph: museum, robots: 5, rho: 0.1, rs: {v2dn: 0.13, vdn: 0.191, ce_pg: 0.117, pd_fac: 0.146, drl_searcher: 0.172, milp: 0.332, fhpe: 0.239, msac_searcher: 0.177}}
  - {graph: museum, robots: 5, rho: 0.2, rs: {v2dn: 0.174, vdn: 0.246, ce_pg: 0.224, pd_fac: 0.182, drl_searcher: 0.205, milp: 0.411, fhpe: 0.388, msac_searcher: 0.216}}
  - {graph: museum, robots: 5, rho: 0.3, rs: {v2dn: 0.198, vdn: 0.28, ce_pg: 0.266, pd_fac: 0.279, drl_searcher: 0.226, milp: 0.465, fhpe: 0.433, msac_searcher: 0.252}}
  - {graph: office, robots: 3, rho: 0.1, rs: {v2dn: 0.202, vdn: 0.264, ce_pg: 0.336, pd_fac: 0.298, drl_searcher: 0.271, milp: 0.42, fhpe: 0.523, msac_searcher: 0.263}}
  - {graph: office, robots: 3, rho: 0.2, rs: {v2dn: 0.239, vdn: 0.311, ce_pg: 0.445, pd_fac: 0.341, drl_searcher: 0.334, milp: 0.435, fhpe: 0.545, msac_searcher: 0.334}}
  - {graph: office, robots: 3, rho: 0.3, rs: {v2dn: 0.28, vdn: 0.353, ce_pg: 0.505, pd_fac: 0.397, drl_searcher: 0.44, milp: 0.49, fhpe: 0.581, msac_searcher: 0.461}}
  - {graph: office, robots: 4, rho: 0.1, rs: {v2dn: 0.158, vdn: 0.221, ce_pg: 0.22, pd_fac: 0.246, drl_searcher: 0.184, milp: 0.413, fhpe: 0.484, msac_searcher: 0.215}}
  - {graph: office, robots: 4, rho: 0.2, rs: {v2dn: 0.189, vdn: 0.27, ce_pg: 0.355, pd_fac: 0.299, drl_searcher: 0.265, milp: 0.415, fhpe: 0.429, msac_searcher: 0.332}}
  - {graph: office, robots: 4, rho: 0.3, rs: {v2dn: 0.249, vdn: 0.351, ce_pg: 0.446, pd_fac: 0.383, drl_searcher: 0.296, milp: 0.444, fhpe: 0.562, msac_searcher: 0.426}}
  - {graph: office, robots: 5, rho: 0.1, rs: {v2dn: 0.103, vdn: 0.192, ce_pg: 0.097, pd_fac: 0.12, drl_searcher: 0.144, milp: 0.382, fhpe: 0.327, msac_searcher: 0.162}}
  - {graph: office, robots: 5, rho: 0.2, rs: {v2dn: 0.16, vdn: 0.23, ce_pg: 0.222, pd_fac: 0.198, drl_searcher: 0.195, milp: 0.403, fhpe: 0.437, msac_searcher: 0.231}}
  - {graph: office, robots: 5, rho: 0.3, rs: {v2dn: 0.188, vdn: 0.253, ce_pg: 0.273, pd_fac: 0.315, drl_searcher: 0.229, milp: 0.431, fhpe: 0.496, msac_searcher: 0.29}}
# Table III: RS under in-execution failures (each robot fails at each step with
# probability rho, in the paper's text; see `schedules` for the authors' code).
in_execution:
  - {graph: museum, robots: 3, rho: 0.04, rs: {v2dn: 0.214, vdn: 0.322, ce_pg: 0.299, pd_fac: 0.321, drl_searcher: 0.312, milp: 0.404, fhpe: 0.543, msac_searcher: 0.356}}
  - {graph: museum, robots: 3, rho: 0.06, rs: {v2dn: 0.289, vdn: 0.437, ce_pg: 0.413, pd_fac: 0.543, drl_searcher: 0.411, milp: 0.554, fhpe: 0.639, msac_searcher: 0.538}}
  - {graph: museum, robots: 3, rho: 0.08, rs: {v2dn: 0.335, vdn: 0.521, ce_pg: 0.529, pd_fac: 0.667, drl_searcher: 0.58, milp: 0.606, fhpe: 0.684, msac_searcher: 0.665}}
  - {graph: museum, robots: 4, rho: 0.04, rs: {v2dn: 0.195, vdn: 0.311, ce_pg: 0.27, pd_fac: 0.282, drl_searcher: 0.286, milp: 0.367, fhpe: 0.459, msac_searcher: 0.305}}
  - {graph: museum, robots: 4, rho: 0.06, rs: {v2dn: 0.269, vdn: 0.373, ce_pg: 0.387, pd_fac: 0.409, drl_searcher: 0.382, milp: 0.418, fhpe: 0.56, msac_searcher: 0.481}}
  - {graph: museum, robots: 4, rho: 0.08, rs: {v2dn: 0.303, vdn: 0.547, ce_pg: 0.489, pd_fac: 0.519, drl_searcher: 0.473, milp: 0.545, fhpe: 0.651, msac_searcher: 0.608}}
  - {graph: museum, robots: 5, rho: 0.04, rs: {v2dn: 0.178, vdn: 0.288, ce_pg: 0.245, pd_fac: 0.194, drl_searcher: 0.248, milp: 0.341, fhpe: 0.318, msac_searcher: 0.257}}
  - {graph: museum, robots: 5, rho: 0.06, rs: {v2dn: 0.23, vdn: 0.294, ce_pg: 0.348, pd_fac: 0.297, drl_searcher: 0.329, milp: 0.401, fhpe: 0.416, msac_searcher: 0.395}}
  - {graph: museum, robots: 5, rho: 0.08, rs: {v2dn: 0.285, vdn: 0.475, ce_pg: 0.423, pd_fac: 0.472, drl_searcher: 0.373, milp: 0.475, fhpe: 0.621, msac_searcher: 0.545}}
  - {graph: office, robots: 3, rho: 0.04, rs: {v2dn: 0.223, vdn: 0.328, ce_pg: 0.229, pd_fac: 0.306, drl_searcher: 0.333, milp: 0.457, fhpe: 0.584, msac_searcher: 0.378}}
  - {graph: office, robots: 3, rho: 0.06, rs: {v2dn: 0.284, vdn: 0.443, ce_pg: 0.471, pd_fac: 0.513, drl_searcher: 0.454, milp: 0.508, fhpe: 0.676, msac_searcher: 0.536}}
  - {graph: office, robots: 3, rho: 0.08, rs: {v2dn: 0.364, vdn: 0.566, ce_pg: 0.591, pd_fac: 0.662, drl_searcher: 0.544, milp: 0.638, fhpe: 0.746, msac_searcher: 0.723}}
  - {graph: office, robots: 4, rho: 0.04, rs: {v2dn: 0.217, vdn: 0.283, ce_pg: 0.218, pd_fac: 0.274, drl_searcher: 0.305, milp: 0.41, fhpe: 0.43, msac_searcher: 0.307}}
  - {graph: office, robots: 4, rho: 0.06, rs: {v2dn: 0.257, vdn: 0.336, ce_pg: 0.43, pd_fac: 0.458, drl_searcher: 0.417, milp: 0.474, fhpe: 0.656, msac_searcher: 0.477}}
  - {graph: office, robots: 4, rho: 0.08, rs: {v2dn: 0.315, vdn: 0.459, ce_pg: 0.542, pd_fac: 0.579, drl_searcher: 0.511, milp: 0.488, fhpe: 0.675, msac_searcher: 0.695}}
  - {graph: office, robots: 5, rho: 0.04, rs: {v2dn: 0.183, vdn: 0.225, ce_pg: 0.163, pd_fac: 0.215, drl_searcher: 0.196, milp: 0.398, fhpe: 0.344, msac_searcher: 0.256}}
  - {graph: office, robots: 5, rho: 0.06, rs: {v2dn: 0.216, vdn: 0.302, ce_pg: 0.309, pd_fac: 0.364, drl_searcher: 0.325, milp: 0.422, fhpe: 0.626, msac_searcher: 0.445}}
  - {graph: office, robots: 5, rho: 0.08, rs: {v2dn: 0.264, vdn: 0.361, ce_pg: 0.362, pd_fac: 0.473, drl_searcher: 0.352, milp: 0.45, fhpe: 0.644, msac_searcher: 0.615}}
# Table IV: V2DN's mean number of the 20 targets caught within t_max = 2n.
multi_target:
  - {failure: predeployment, graph: museum, robots: 3, rho: 0.1, v2dn_caught: 16.47}
  - {failure: predeployment, graph: museum, robots: 3, rho: 0.2, v2dn_caught: 15.68}
  - {failure: predeployment, graph: museum, robots: 3, rho: 0.3, v2dn_caught: 14.17}
  - {failure: predeployment, graph: museum, robots: 4, rho: 0.1, v2dn_caught: 16.45}
  - {failure: predeployment, graph: museum, robots: 4, rho: 0.2, v2dn_caught: 16.16}
  - {failure: predeployment, graph: museum, robots: 4, rho: 0.3, v2dn_caught: 14.76}
  - {failure: predeployment, graph: museum, robots: 5, rho: 0.1, v2dn_caught: 17.98}
  - {failure: predeployment, graph: museum, robots: 5, rho: 0.2, v2dn_caught: 16.4}
  - {failure: predeployment, graph: museum, robots: 5, rho: 0.3, v2dn_caught: 15.52}
  - {failure: predeployment, graph: office, robots: 3, rho: 0.1, v2dn_caught: 17.13}
  - {failure: predeployment, graph: office, robots: 3, rho: 0.2, v2dn_caught: 15.29}
  - {failure: predeployment, graph: office, robots: 3, rho: 0.3, v2dn_caught: 14.38}
  - {failure: predeployment, graph: office, robots: 4, rho: 0.1, v2dn_caught: 17.25}
  - {failure: predeployment, graph: office, robots: 4, rho: 0.2, v2dn_caught: 16.8}
  - {failure: predeployment, graph: office, robots: 4, rho: 0.3, v2dn_caught: 14.63}
  - {failure: predeployment, graph: office, robots: 5, rho: 0.1, v2dn_caught: 18.12}
  - {failure: predeployment, graph: office, robots: 5, rho: 0.2, v2dn_caught: 16.96}
  - {failure: predeployment, graph: office, robots: 5, rho: 0.3, v2dn_caught: 14.85}
  - {failure: in_execution, graph: museum, robots: 3, rho: 0.04, v2dn_caught: 16.88}
  - {failure: in_execution, graph: museum, robots: 3, rho: 0.06, v2dn_caught: 13.35}
  - {failure: in_execution, graph: museum, robots: 3, rho: 0.08, v2dn_caught: 12.14}
  - {failure: in_execution, graph: museum, robots: 4, rho: 0.04, v2dn_caught: 17.14}
  - {failure: in_execution, graph: museum, robots: 4, rho: 0.06, v2dn_caught: 15.34}
  - {failure: in_execution, graph: museum, robots: 4, rho: 0.08, v2dn_caught: 11.38}
  - {failure: in_execution, graph: museum, robots: 5, rho: 0.04, v2dn_caught: 17.55}
  - {failure: in_execution, graph: museum, robots: 5, rho: 0.06, v2dn_caught: 14.66}
  - {failure: in_execution, graph: museum, robots: 5, rho: 0.08, v2dn_caught: 12.92}
  - {failure: in_execution, graph: office, robots: 3, rho: 0.04, v2dn_caught: 15.71}
  - {failure: in_execution, graph: office, robots: 3, rho: 0.06, v2dn_caught: 14.82}
  - {failure: in_execution, graph: office, robots: 3, rho: 0.08, v2dn_caught: 14.65}
  - {failure: in_execution, graph: office, robots: 4, rho: 0.04, v2dn_caught: 16.85}
  - {failure: in_execution, graph: office, robots: 4, rho: 0.06, v2dn_caught: 15.23}
  - {failure: in_execution, graph: office, robots: 4, rho: 0.08, v2dn_caught: 14.39}
  - {failure: in_execution, graph: office, robots: 5, rho: 0.04, v2dn_caught: 17.1}
  - {failure: in_execution, graph: office, robots: 5, rho: 0.06, v2dn_caught: 15.79}
  - {failure: in_execution, graph: office, robots: 5, rho: 0.08, v2dn_caught: 15.25}
# Table V: V2DN's RS against the reactive adversarial target.
adversarial:
  - {failure: predeployment, graph: museum, robots: 3, rho: 0.1, v2dn_rs: 0.507}
  - {failure: predeployment, graph: museum, robots: 3, rho: 0.2, v2dn_rs: 0.549}
  - {failure: predeployment, graph: museum, robots: 3, rho: 0.3, v2dn_rs: 0.568}
  - {failure: predeployment, graph: museum, robots: 4, rho: 0.1, v2dn_rs: 0.494}
  - {failure: predeployment, graph: museum, robots: 4, rho: 0.2, v2dn_rs: 0.547}
  - {failure: predeployment, graph: museum, robots: 4, rho: 0.3, v2dn_rs: 0.554}
  - {failure: predeployment, graph: museum, robots: 5, rho: 0.1, v2dn_rs: 0.497}
  - {failure: predeployment, graph: museum, robots: 5, rho: 0.2, v2dn_rs: 0.528}
  - {failure: predeployment, graph: museum, robots: 5, rho: 0.3, v2dn_rs: 0.553}
  - {failure: predeployment, graph: office, robots: 3, rho: 0.1, v2dn_rs: 0.685}
  - {failure: predeployment, graph: office, robots: 3, rho: 0.2, v2dn_rs: 0.717}
  - {failure: predeployment, graph: office, robots: 3, rho: 0.3, v2dn_rs: 0.783}
  - {failure: predeployment, graph: office, robots: 4, rho: 0.1, v2dn_rs: 0.667}
  - {failure: predeployment, graph: office, robots: 4, rho: 0.2, v2dn_rs: 0.671}
  - {failure: predeployment, graph: office, robots: 4, rho: 0.3, v2dn_rs: 0.744}
  - {failure: predeployment, graph: office, robots: 5, rho: 0.1, v2dn_rs: 0.575}
  - {failure: predeployment, graph: office, robots: 5, rho: 0.2, v2dn_rs: 0.603}
  - {failure: predeployment, graph: office, robots: 5, rho: 0.3, v2dn_rs: 0.646}
  - {failure: in_execution, graph: museum, robots: 3, rho: 0.04, v2dn_rs: 0.427}
  - {failure: in_execution, graph: museum, robots: 3, rho: 0.06, v2dn_rs: 0.567}
  - {failure: in_execution, graph: museum, robots: 3, rho: 0.08, v2dn_rs: 0.61}
  - {failure: in_execution, graph: museum, robots: 4, rho: 0.04, v2dn_rs: 0.41}
  - {failure: in_execution, graph: museum, robots: 4, rho: 0.06, v2dn_rs: 0.517}
  - {failure: in_execution, graph: museum, robots: 4, rho: 0.08, v2dn_rs: 0.607}
  - {failure: in_execution, graph: museum, robots: 5, rho: 0.04, v2dn_rs: 0.396}
  - {failure: in_execution, graph: museum, robots: 5, rho: 0.06, v2dn_rs: 0.532}
  - {failure: in_execution, graph: museum, robots: 5, rho: 0.08, v2dn_rs: 0.602}
  - {failure: in_execution, graph: office, robots: 3, rho: 0.04, v2dn_rs: 0.545}
  - {failure: in_execution, graph: office, robots: 3, rho: 0.06, v2dn_rs: 0.631}
  - {failure: in_execution, graph: office, robots: 3, rho: 0.08, v2dn_rs: 0.779}
  - {failure: in_execution, graph: office, robots: 4, rho: 0.04, v2dn_rs: 0.53}
  - {failure: in_execution, graph: office, robots: 4, rho: 0.06, v2dn_rs: 0.618}
  - {failure: in_execution, graph: office, robots: 4, rho: 0.08, v2dn_rs: 0.77}
  - {failure: in_execution, graph: office, robots: 5, rho: 0.04, v2dn_rs: 0.489}
  - {failure: in_execution, graph: office, robots: 5, rho: 0.06, v2dn_rs: 0.694}
  - {failure: in_execution, graph: office, robots: 5, rho: 0.08, v2dn_rs: 0.768}
# The authors' code replaces Table III's per-step failures by fixed schedules:
# at each listed step one functioning robot chosen uniformly fails
# (rl_utils.py in the authors' repository; baselines.md divergence 7).
schedules:
  - {robots: 3, rho: 0.04, steps: [8, 21]}
  - {robots: 3, rho: 0.06, steps: [6, 14]}
  - {robots: 3, rho: 0.08, steps: [4, 10]}
  - {robots: 4, rho: 0.04, steps: [6, 15, 28]}
  - {robots: 4, rho: 0.06, steps: [4, 10, 18]}
  - {robots: 4, rho: 0.08, steps: [3, 7, 13]}
  - {robots: 5, rho: 0.04, steps: [5, 11, 20, 33]}
  - {robots: 5, rho: 0.06, steps: [3, 7, 13, 21]}
  - {robots: 5, rho: 0.08, steps: [2, 6, 9, 16]}
