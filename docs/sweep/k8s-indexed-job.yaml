# A sweep as a Kubernetes Indexed Job: pod i (JOB_COMPLETION_INDEX = i,
# 0-based) runs `mgfmu sweep --shard (i+1)/N` into the shared volume; when
# the Job is complete, `mgfmu sweep-merge` (k8s-merge-job.yaml, or by hand)
# writes the CSV of the whole sweep. See docs/federation.md.
#
#   kubectl apply -f docs/sweep/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/mgfmu-sweep --timeout=24h
#   kubectl apply -f docs/sweep/k8s-merge-job.yaml
#
# The image must hold `mgfmu`; the volume `mgfmu-sweep` holds the system
# (system/reference.ssp), the sweep file (sweep.toml) and receives the CSVs.
# N is `completions` (and the `N` variable): keep them equal.
apiVersion: batch/v1
kind: Job
metadata:
  name: mgfmu-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: mgfmu:latest
          env:
            - name: N
              value: "8"
          command: ["sh", "-c"]
          args:
            - >-
              K=$((JOB_COMPLETION_INDEX + 1)) &&
              mgfmu sweep /data/system/reference.ssp --sweep /data/sweep.toml
              --shard "$K/$N" --threads 2 --quiet --out "/data/out/shard-$K-of-$N.csv"
          resources:
            requests: { cpu: "2", memory: 1Gi }
            limits: { cpu: "2", memory: 2Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: mgfmu-sweep
