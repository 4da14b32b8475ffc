# A gvdeploy sweep as a Kubernetes Indexed Job: pod i gets JOB_COMPLETION_INDEX=i, and
# `--shards` is the Job's completions. The shards go to a shared volume (a ReadWriteMany claim
# named gvdeploy-campaign); merge them after with
#   gvdeploy sweep merge /campaign/shard-* --out /campaign/merged
# Exit code 3 (a run was unsafe, its rows written all the same) is a shard done, not a pod to
# retry: the command maps it to 0, and the merge exits 3 for the whole sweep.
apiVersion: batch/v1
kind: Job
metadata:
  name: gvdeploy-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: ghcr.io/your-lab/gvdeploy:latest # an image with the gvdeploy binary
          command: ["sh", "-c", "gvdeploy sweep /scenario/paper.toml --runs 1000 --shards 4 --out /campaign; c=$?; [ $c -eq 3 ] && exit 0; exit $c"]
          resources:
            requests: { cpu: "2" }
          volumeMounts:
            - { name: scenario, mountPath: /scenario }
            - { name: campaign, mountPath: /campaign }
      volumes:
        - name: scenario
          configMap: { name: gvdeploy-scenario }
        - name: campaign
          persistentVolumeClaim: { claimName: gvdeploy-campaign }
