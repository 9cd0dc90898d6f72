# Kubernetes Indexed Job: the full robustness matrix in N shards, one pod per shard
# (scripts/robustness run --shard K/N with K = JOB_COMPLETION_INDEX + 1). Every pod writes its
# cells under /results/shards/K on a shared volume; afterwards one merge builds the table:
#   kubectl apply -f docker/robustness_job.yaml
#   kubectl wait --for=condition=complete job/legwheel-robustness --timeout=6h
#   kubectl run merge --rm -i --image=legwheel-matrix:latest --overrides='...same volume...' \
#     -- /opt/legwheel/scripts/robustness merge --out /results/table /results/shards/*
# The image is docker/Dockerfile.matrix (legwheel-matrix:latest, loaded into the cluster's
# nodes or pushed to its registry). Change completions/parallelism and SHARDS together.
apiVersion: batch/v1
kind: Job
metadata:
  name: legwheel-robustness
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: matrix
          image: legwheel-matrix:latest
          imagePullPolicy: IfNotPresent
          env:
            - name: SHARDS
              value: "8"
          command: ["/bin/sh", "-c"]
          # --resume: a restarted pod keeps the cells it already finished.
          args:
            - >-
              K=$((JOB_COMPLETION_INDEX + 1)) &&
              exec /opt/legwheel/scripts/robustness run --matrix full --shard $K/$SHARDS
              --jobs 2 --resume --out /results/shards/$K
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: legwheel-robustness-results
