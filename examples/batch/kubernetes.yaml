# A Kubernetes Indexed Job: 16 pods, each the shard JOB_COMPLETION_INDEX of 16 of one pipeline, outputs and
# manifests on a shared volume. kubectl apply -f examples/batch/kubernetes.yaml; when it completes, merge:
#   zahir manifest merge /data/out/manifest-*.jsonl -o /data/out/manifest.jsonl
# The image holds zahir (built with the release preset) and Mesa's llvmpipe; the pipeline and its models are on
# the volume (relative paths start at the pipeline file's folder). A failed pod is retried with --resume, which
# keeps what its manifest says is done.
apiVersion: batch/v1
kind: Job
metadata:
  name: zahir-batch
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: zahir
          image: registry.example/zahir:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              mkdir -p /data/out &&
              zahir run /data/pipeline.toml --shard "$JOB_COMPLETION_INDEX/16"
              --manifest "/data/out/manifest-$JOB_COMPLETION_INDEX.jsonl" --resume --progress json
          resources:
            requests: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: zahir-data}
