# clshade batch as a Kubernetes Indexed Job: pod K of `completions` renders
# shard K (the manifest's jobs whose index mod N == K). Kubernetes sets
# JOB_COMPLETION_INDEX in each pod; the count comes from CLSHADE_SHARD_COUNT,
# which must equal `completions`. /out must be a volume all pods share
# (ReadWriteMany). A pod that is retried skips the outputs it already wrote.
#
#   kubectl apply -f tools/cluster/k8s_indexed_job.yaml
#   kubectl wait --for=condition=complete job/clshade-batch --timeout=1h
#
# Then the contact sheets and one summary of the whole batch: run the same
# command once without an index (e.g. a one-pod Job with the same volume and
# no completionMode); it skips every complete render.
#
# The image: Debian 12 with the repository built, e.g. tools/cluster/Dockerfile.
apiVersion: batch/v1
kind: Job
metadata:
  name: clshade-batch
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 8            # with Kubernetes ≥ 1.29, backoffLimitPerIndex: 2 retries each shard on its own
  template:
    spec:
      restartPolicy: Never   # exit 1 means a render failed: retrying as a new pod resumes it
      containers:
        - name: clshade
          image: registry.example.com/clshade:latest
          command: ["/clshade/build/clshade", "batch", "/clshade/scenes/batch/orbit.json",
                    "-o", "/out", "--progress", "lines"]
          env:
            - name: CLSHADE_SHARD_COUNT
              value: "8"     # = completions
            - name: POCL_MAX_PTHREAD_COUNT
              value: "4"     # = the CPU request
          resources:
            requests: { cpu: "4", memory: 2Gi }
            limits: { memory: 4Gi }
          volumeMounts:
            - { name: out, mountPath: /out }
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: clshade-out
