"""Ray on this machine: loopback only, no dashboard, no usage statistics, every process stopped.

``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`` makes Ray take 127.0.0.1 as this node's address when
a driver joins a cluster by a loopback address (otherwise it swaps in the machine's outward
address). Both variables are set before Ray is imported."""

import os

os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"

import pytest  # noqa: E402

ray = pytest.importorskip("ray", reason="Ray is not installed (pip install ray): the Ray tests cannot run")
from ray.cluster_utils import Cluster  # noqa: E402

LOOPBACK = "127.0.0.1"

@pytest.fixture
def local_ray():
    """``ray.init()`` on this machine, shut down even if the test fails."""
    assert not ray.is_initialized()
    ray.init(num_cpus=2, _node_ip_address=LOOPBACK, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()


@pytest.fixture(scope="module")
def cluster():
    """A head and a second node, one CPU each, both on 127.0.0.1; this process is its driver."""
    assert not ray.is_initialized()
    c = Cluster(
        initialize_head=True,
        head_node_args=dict(num_cpus=1, node_ip_address=LOOPBACK, include_dashboard=False),
    )
    try:
        c.add_node(num_cpus=1, node_ip_address=LOOPBACK)
        c.wait_for_nodes()
        ray.init(address=c.address, _node_ip_address=LOOPBACK, log_to_driver=False)
        yield c
    finally:
        ray.shutdown()
        c.shutdown()
