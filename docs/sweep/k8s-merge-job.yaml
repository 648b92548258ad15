# The merge of docs/sweep/k8s-indexed-job.yaml's shards: apply it once that
# Job is complete. It fails, naming the runs, if a shard is missing or failed.
apiVersion: batch/v1
kind: Job
metadata:
  name: mgfmu-sweep-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: mgfmu:latest
          command: ["sh", "-c"]
          args:
            - mgfmu sweep-merge /data/out/shard-*-of-8.csv --sweep /data/sweep.toml --out /data/out/sweep.csv
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: mgfmu-sweep
